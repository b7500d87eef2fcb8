#!/usr/bin/env bash
# Reproduces the incidence-angle measurement in docs/intensity-model.md ("Incidence
# angle"): range-only against (range bin, incidence bin) models, trained and tested on
# readings of the simulated world (footing-collect, footing-world-scan).
#
# Usage: bench/intensity/run_incidence_experiment.sh [BUILD_DIR [WORK_DIR]]
#   BUILD_DIR  a host build with footing-collect, footing-world-scan and
#              footing-incidence-experiment built (default build/host)
#   WORK_DIR   where the readings (~0.7 GB) and results go (default /tmp/footing-incidence)
# Deterministic: every reading comes from the scenarios' seeds. About 4 minutes of CPU.
# Part L repeats the main comparison in a world whose four materials are all Lambertian
# (incidence_weight 1: the strongest incidence dependence a diffuse surface has), from
# scenario copies with a laser: section added (bench/README.md), written to WORK_DIR.
set -euo pipefail
if [[ "${1:-}" == "--help" || "${1:-}" == "-h" ]]; then
  sed -n '2,13p' "$0" | sed 's/^# \{0,1\}//'
  exit 0
fi
src=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$src/build/host}" && pwd)
work=${2:-/tmp/footing-incidence}
mkdir -p "$work"
cd "$work"
collect=$build/sim/world/tools/footing-collect
scan=$build/sim/world/tools/footing-world-scan
exp=$build/bench/intensity/footing-incidence-experiment
to_readings=$src/bench/intensity/scan_to_readings.py
for t in "$collect" "$scan" "$exp"; do
  [[ -x $t ]] || { echo "run_incidence_experiment: $t is not built" >&2; exit 1; }
done

# Training collections: the robot's geometry (sensor 0.2-0.5 m up; what the bench trains
# on) and incidence uniform in 0-85 degrees at every range. Test collections: other seeds.
"$collect" --scenario outdoor1 --per-material 1000000 --out col_ground_train.csv 2>/dev/null
"$collect" --scenario outdoor2 --per-material 200000 --out col_ground_test.csv 2>/dev/null
"$collect" --scenario outdoor1 --geometry uniform --per-material 1000000 --out col_uniform_train.csv 2>/dev/null
"$collect" --scenario outdoor2 --geometry uniform --per-material 200000 --out col_uniform_test.csv 2>/dev/null
# The scenes: 45 s of scans each, the bench's scan window, ground-truth segments.
scenes=(sidewalk1 sidewalk2 outdoor1 outdoor2 outdoor3)
for s in "${scenes[@]}"; do
  "$scan" --scenario "$s" --seconds 45 --out "steps_$s.csv" >/dev/null
  /usr/bin/python3 "$to_readings" --steps "steps_$s.csv" --out "scan_$s.csv" --tag "${s}_" 2>/dev/null
  /usr/bin/python3 "$to_readings" --steps "steps_$s.csv" --out "scan5_$s.csv" --tag "${s}_" --segment-size 5 2>/dev/null
  rm "steps_$s.csv"
done
all=scan_sidewalk1.csv,scan_sidewalk2.csv,scan_outdoor1.csv,scan_outdoor2.csv,scan_outdoor3.csv
all5=${all//scan_/scan5_}

run() {  # name, then footing-incidence-experiment's arguments
  local name=$1
  shift
  "$exp" "$@" >"$name.txt"
  echo "== $name: $*"
  grep -E '^incidence bins|^range-only|^range x incidence|^difference' "$name.txt"
}

run A1_collect_to_scenes_k4 --train col_ground_train.csv --test "$all" --segment-column segment
run A2_collect_to_scenes_k8 --train col_ground_train.csv --test "$all" --segment-column segment --incidence-bins 8
run A3_collect_to_scenes_seg5_k8 --train col_ground_train.csv --test "$all5" --segment-column segment --incidence-bins 8
run A4_collect_to_scenes_k8_noise3 --train col_ground_train.csv --test "$all" --segment-column segment \
  --incidence-bins 8 --incidence-noise-deg 3
run A5_collect_to_scenes_seg5_k8_noise3 --train col_ground_train.csv --test "$all5" --segment-column segment \
  --incidence-bins 8 --incidence-noise-deg 3
run B1_collect_to_collect_k8 --train col_ground_train.csv --test col_ground_test.csv --segment-size 5 --incidence-bins 8
run C1_scenes_by_scene_a --train scan_sidewalk1.csv,scan_outdoor1.csv,scan_outdoor3.csv \
  --test scan_sidewalk2.csv,scan_outdoor2.csv --segment-column segment
run C2_scenes_by_scene_b --train scan_sidewalk2.csv,scan_outdoor2.csv \
  --test scan_sidewalk1.csv,scan_outdoor1.csv,scan_outdoor3.csv --segment-column segment
run D1_uniform_to_uniform --train col_uniform_train.csv --test col_uniform_test.csv --segment-size 5
run D2_uniform_to_scenes --train col_uniform_train.csv --test "$all" --segment-column segment

# L: the same world with every material Lambertian.
mkdir -p lambert
for s in "${scenes[@]}"; do
  {
    cat "$src/sim/scenarios/$s.yaml"
    printf 'laser:\n  materials:\n'
    for m in grass sand concrete metal; do printf '    %s: {incidence_weight: 1.0}\n' "$m"; done
  } >"lambert/$s.yaml"
  "$scan" --scenario "lambert/$s.yaml" --seconds 45 --out "lambert/steps_$s.csv" >/dev/null
  /usr/bin/python3 "$to_readings" --steps "lambert/steps_$s.csv" --out "lambert/scan_$s.csv" --tag "${s}_" 2>/dev/null
  /usr/bin/python3 "$to_readings" --steps "lambert/steps_$s.csv" --out "lambert/scan5_$s.csv" --tag "${s}_" \
    --segment-size 5 2>/dev/null
  rm "lambert/steps_$s.csv"
done
"$collect" --scenario lambert/outdoor1.yaml --per-material 1000000 --out lambert/col_ground_train.csv 2>/dev/null
"$collect" --scenario lambert/outdoor2.yaml --per-material 200000 --out lambert/col_ground_test.csv 2>/dev/null
lall=lambert/${all//,/,lambert/}
lall5=${lall//scan_/scan5_}
run L1_lambert_collect_to_scenes_k8 --train lambert/col_ground_train.csv --test "$lall" --segment-column segment \
  --incidence-bins 8
run L2_lambert_collect_to_scenes_seg5_k8 --train lambert/col_ground_train.csv --test "$lall5" \
  --segment-column segment --incidence-bins 8
run L3_lambert_collect_to_scenes_seg5_k8_noise3 --train lambert/col_ground_train.csv --test "$lall5" \
  --segment-column segment --incidence-bins 8 --incidence-noise-deg 3
run L4_lambert_collect_to_collect_k8 --train lambert/col_ground_train.csv --test lambert/col_ground_test.csv \
  --segment-size 5 --incidence-bins 8
echo "full outputs (per material): $work/*.txt"
