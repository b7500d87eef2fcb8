#!/usr/bin/env bash
# ctest foxglove_mcap_screenshots: scripts/mcap-screenshots renders every channel of the
# sample MCAP (the pictures of docs/visualisation.md come from the same script on the
# demo's file). Exit 77 (skipped) without Debian's python3-matplotlib, saying so.
#   run_screenshots.sh WRITER SOURCE_DIR OUT_DIR
set -euo pipefail
writer=$1 src=$2 out=$3
if ! /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  echo "foxglove_mcap_screenshots: SKIPPED: /usr/bin/python3 has no matplotlib (scripts/setup installs python3-matplotlib)"
  exit 77
fi
rm -rf "$out" && mkdir -p "$out"
"$writer" "$out/sample.mcap"
"$src/scripts/mcap-screenshots" "$out/sample.mcap" "$out/png"
for c in camera_image camera_overlay laser_scan points_labelled map_terrain tf can log; do
  [ -s "$out/png/$c.png" ] || { echo "foxglove_mcap_screenshots: no picture of $c" >&2; exit 1; }
done
# A truncated file is refused with the reason, not drawn from.
head -c 5000 "$out/sample.mcap" > "$out/cut.mcap"
if "$src/scripts/mcap-screenshots" "$out/cut.mcap" "$out/cut" 2> "$out/cut.err"; then
  echo "foxglove_mcap_screenshots: a truncated file was drawn from" >&2
  exit 1
fi
echo "foxglove_mcap_screenshots: 8 pictures; truncated file refused: $(cat "$out/cut.err")"
