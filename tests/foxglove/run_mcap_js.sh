#!/usr/bin/env bash
# ctest foxglove_mcap_js: writes the sample MCAP (every channel) and reads it with
# Foxglove's own reader, @mcap/core (tests/js/mcap/check_mcap.js): summary, indexes,
# CRCs, every message against its schema; then cuts and corrupts copies of it, each of
# which must be reported. Exit 77 (ctest: skipped) when node or the npm packages
# (scripts/setup installs them) are missing, saying which.
#   run_mcap_js.sh WRITER JS_DIR OUT_DIR
set -euo pipefail
writer=$1 js=$2 out=$3
if ! command -v node >/dev/null; then
  echo "foxglove_mcap_js: SKIPPED: node is not installed (scripts/setup installs nodejs)"
  exit 77
fi
if [ ! -d "$js/node_modules/@mcap/core" ] || [ ! -d "$js/node_modules/@foxglove/schemas" ]; then
  echo "foxglove_mcap_js: SKIPPED: $js/node_modules lacks @mcap/core or @foxglove/schemas (run scripts/setup: npm ci there)"
  exit 77
fi
mkdir -p "$out"
"$writer" "$out/sample.mcap"
node "$js/check_mcap.js" "$out/sample.mcap" --min-per-topic 20 \
  --expect-topics /camera/image,/camera/overlay,/laser/scan,/points/labelled,/map/terrain,/tf,/log,/can
node "$js/check_mcap.js" --damage-selftest "$out/sample.mcap"
# The checker itself must refuse a damaged file (exit 1 with a reason).
head -c $(( $(stat -c %s "$out/sample.mcap") / 2 )) "$out/sample.mcap" > "$out/cut.mcap"
if node "$js/check_mcap.js" "$out/cut.mcap" 2> "$out/cut.err"; then
  echo "foxglove_mcap_js: a file cut in half was accepted" >&2
  exit 1
fi
echo "foxglove_mcap_js: a file cut in half is refused: $(cat "$out/cut.err")"
