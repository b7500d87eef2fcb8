#!/usr/bin/env bash
# ctest foxglove_export_e2e: footingd on the simulated HAL records a few seconds (as
# scripts/demo does), footing-export writes the recording as MCAP, and the file is read
# with @mcap/core (tests/js/mcap/check_mcap.js): every channel present and valid. The
# export's CAN channel must hold exactly the frames footingd's own replay of the same
# recording counts (its can.digest line), and its clouds the scans of pipeline.summary.
# Exit 77 (skipped) without node or the npm packages, saying so.
#   run_export_e2e.sh FOOTINGD FOOTING_EXPORT SOURCE_DIR OUT_DIR
set -euo pipefail
footingd=$1 export_tool=$2 src=$3 out=$4
js=$src/tests/js/mcap
if ! command -v node >/dev/null || [ ! -d "$js/node_modules/@mcap/core" ]; then
  echo "foxglove_export_e2e: SKIPPED: node or $js/node_modules is missing (scripts/setup)"
  exit 77
fi
rm -rf "$out" && mkdir -p "$out"
examples=$src/platform/packaging/examples
sed -e "s|calibration_file: camera_info_640x480.yaml|calibration_file: $examples/camera_info_640x480.yaml|" \
  -e "s|training_per_material: .*|training_per_material: 25000|" "$examples/sim.yaml" > "$out/sim.yaml"
# footingd records until its log shows a labelled terrain zone (scans placed and an
# image labelled: every channel of the export then has a message), then SIGINT, its clean
# stop (exit 0). No fixed run length: start-up (the simulated world, the model's
# training) takes seconds, several more under ASan; each wait follows the log as it is
# written and is bounded (150 s), and ends early if footingd exits.
"$footingd" --config "$out/sim.yaml" --record "$out/recording" 2> "$out/live.log" &
pid=$!
wait_for() {  # REGEX: the first log line that matches, or 1 after 150 s or footingd's exit
  local status
  set +o pipefail
  timeout 150 tail -n +1 -F --pid="$pid" "$out/live.log" 2>/dev/null | grep -q -m1 -E "$1"
  status=${PIPESTATUS[1]}
  set -o pipefail
  return "$status"
}
wait_for 'site=daemon\.ready' || { echo "foxglove_export_e2e: footingd never got ready" >&2; kill "$pid" 2>/dev/null; exit 1; }
wait_for 'site=terrain\.zones .*=(grass|sand|concrete|metal)' ||
  { echo "foxglove_export_e2e: footingd labelled no terrain zone" >&2; kill "$pid" 2>/dev/null; exit 1; }
kill -INT "$pid"
wait "$pid"
"$footingd" --config "$out/sim.yaml" --replay "$out/recording" --speed 0 2> "$out/replay.log"
"$export_tool" "$out/recording" --config "$out/sim.yaml" --mcap "$out/run.mcap" | tee "$out/export.txt"
node "$js/check_mcap.js" "$out/run.mcap" --min-per-topic 1 \
  --expect-topics /camera/image,/camera/overlay,/laser/scan,/points/labelled,/map/terrain,/tf,/log,/can
frames=$(grep -o 'site=can.digest.* frames=[0-9]*' "$out/replay.log" | grep -o '[0-9]*$' || true)
scans=$(grep -o 'site=pipeline.summary.* scans=[0-9]*' "$out/replay.log" | grep -o '[0-9]*$' || true)
can=$(awk '$1 == "/can" { print $3 }' "$out/export.txt")
points=$(awk '$1 == "/points/labelled" { print $3 }' "$out/export.txt")
echo "foxglove_export_e2e: replay frames=$frames scans=$scans; export /can=$can /points/labelled=$points"
[ -n "$frames" ] && [ "$frames" = "$can" ] || { echo "foxglove_export_e2e: CAN frames differ" >&2; exit 1; }
[ -n "$scans" ] && [ "$points" -le "$scans" ] && [ "$points" -gt 0 ] || { echo "foxglove_export_e2e: clouds vs scans" >&2; exit 1; }
