#!/bin/bash
# footing-scan against footing-sim-hokuyo, over a pty and over loopback TCP, with faults
# injected by the simulator. Usage: footing_scan_vs_sim.sh SIM SCAN [EMULATOR...]
# Waits are bounded polls for a file to appear (the simulator has no other way to say
# "ready"); nothing sleeps to let something happen.
set -u
sim=$1
scan=$2
shift 2
emu=("$@")
dir=$(mktemp -d /tmp/footing-scan-test.XXXXXX)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; wait "$p" 2>/dev/null; done
  rm -rf "$dir"
}
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

wait_for() {  # a file, up to ~10 s
  for _ in $(seq 200); do [ -e "$1" ] && return 0; sleep 0.05; done
  fail "$1 did not appear"
}

check_csv() {  # file, scans expected, values per scan
  local f=$1 n=$2 per=$3
  head -1 "$f" | grep -qx 'scan,step,angle_rad,range_m,error_code,intensity,sensor_time_ms,host_time_ns' ||
    fail "$f: bad header"
  local rows
  rows=$(($(wc -l <"$f") - 1))
  [ "$rows" -eq $((n * per)) ] || fail "$f: $rows rows, expected $((n * per))"
  # scan index runs 0..n-1; sensor time never decreases; an error code row has no range
  awk -F, -v n="$n" 'NR > 1 {
      if ($1 < 0 || $1 >= n) { print "bad scan index " $1; exit 1 }
      if ($7 < last) { print "sensor time went back"; exit 1 } last = $7
      if (($4 == "") == ($5 == "")) { print "range and error code both or neither: " $0; exit 1 }
    }' "$f" || fail "$f: bad rows"
}

# 1. pty, distance + intensity, faults every 5th scan.
"${emu[@]}" "$sim" --pty "$dir/tty" --duration-s 60 --fault-every 5 2>"$dir/sim1.log" &
pids+=($!)
wait_for "$dir/tty"
"${emu[@]}" "$scan" --device "$dir/tty" --count 8 --out "$dir/pty.csv" --timeout-s 30 2>"$dir/scan1.log" ||
  { cat "$dir/scan1.log"; fail "footing-scan over the pty"; }
check_csv "$dir/pty.csv" 8 1081
grep -q 'footing-scan: 8 scans written; dropped scans [1-9]' "$dir/scan1.log" ||
  { cat "$dir/scan1.log"; fail "dropped scans not reported"; }

# 2. TCP, distance only, a window, PCD of the last scan and CSV of another run.
"${emu[@]}" "$sim" --tcp 0 --port-file "$dir/port" --duration-s 60 --fault-every 3 2>"$dir/sim2.log" &
pids+=($!)
wait_for "$dir/port"
port=$(cat "$dir/port")
"${emu[@]}" "$scan" --host "127.0.0.1:$port" --count 5 --distance-only --first 400 --last 680 \
  --out "$dir/tcp.csv" --timeout-s 30 2>"$dir/scan2.log" || { cat "$dir/scan2.log"; fail "footing-scan over TCP"; }
check_csv "$dir/tcp.csv" 5 281
awk -F, 'NR > 1 && $6 != "" { print "intensity in a distance-only scan"; exit 1 }' "$dir/tcp.csv" || fail "MD rows"
"${emu[@]}" "$scan" --host "127.0.0.1:$port" --count 2 --out "$dir/tcp.pcd" --timeout-s 30 2>"$dir/scan3.log" ||
  { cat "$dir/scan3.log"; fail "footing-scan PCD over TCP"; }
grep -qx 'FIELDS x y z intensity' "$dir/tcp.pcd" || fail "PCD fields"
grep -qx 'POINTS 1081' "$dir/tcp.pcd" || fail "PCD points"
[ "$(($(wc -l <"$dir/tcp.pcd") - 11))" -eq 1081 ] || fail "PCD rows"

# 3. --info and a bad argument.
"${emu[@]}" "$scan" --host "127.0.0.1:$port" --info >"$dir/info.txt" 2>/dev/null || fail "--info"
grep -q '^PROD: SOKUIKI Sensor TOP-URG UTM-30LX$' "$dir/info.txt" || fail "--info PROD"
grep -q '^AFRT: 540$' "$dir/info.txt" || fail "--info AFRT"
"${emu[@]}" "$scan" --device 2>/dev/null
[ $? -eq 2 ] || fail "usage error exit status"
echo "footing-scan against the simulator: pty and TCP ok"
