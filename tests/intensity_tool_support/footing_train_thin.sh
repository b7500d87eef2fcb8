#!/bin/sh
# footing-train refuses to write a model too thin to classify (issue 18): one reading, and
# a few hundred spread over a metre, both exit 1 with a message naming the readings file,
# the material and the reason, and write no model file.
#   footing_train_thin.sh FOOTING_TRAIN WORK_DIR [EMULATOR...]
set -u
train=$1
work=$2
shift 2
emu="$*"  # empty natively; the emulator and its options in cross builds
mkdir -p "$work"
fail=0
check() {  # name csv-body expected-text
  csv="$work/$1.csv"
  model="$work/$1.model"
  rm -f "$model"
  printf 'range_m,intensity,material\n%b' "$2" > "$csv"
  out=$($emu "$train" --readings "$csv" --out "$model" 2>&1)
  rc=$?
  if [ "$rc" -ne 1 ]; then echo "FAIL $1: exit $rc, expected 1"; fail=1; fi
  if [ -e "$model" ]; then echo "FAIL $1: wrote $model"; fail=1; fi
  case "$out" in
    *"$csv: no usable model from these readings: $3"*) echo "ok $1" ;;
    *) echo "FAIL $1: message missing '$3'"; fail=1 ;;
  esac
  echo "$out" | tail -1
}
check one_row '1.0,2000,grass\n' 'material grass: no fitted bin, 1 readings over 1 bins'
rows=$(awk 'BEGIN { for (i = 0; i < 300; ++i) printf "%.3f,%d,sand\\n", 1 + i / 300, 1000 + i % 7 }')
check sparse "$rows" 'material sand: no fitted bin, 300 readings'
exit $fail
