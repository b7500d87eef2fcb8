#!/usr/bin/python3
"""Instructions per segmented frame, per frame decode and per scan, counted by callgrind (issue #17).

Wall time on a shared 2-core server says little about the robot's ARM board, so this
script counts instructions, which do not depend on the machine's load. It runs footingd's
replay of a recording under `valgrind --tool=callgrind` (Debian valgrind; about 50 times
slower than native: a couple of minutes for the brief's 208-scan recording) and reads, from
the callgrind output, the inclusive instruction count and the number of calls of each
function on the camera path and on the scan path:

  segmented frame   FelzenszwalbSegmenter::segment (a replay segments on the loop thread)
  frame decode      decode_frame (YUYV or MJPEG to RGB8, hal/pixel_format)
  scan path         HokuyoScanner::read_scan (SCIP decode), TerrainPipeline::on_scan
                    (3D points, streaming classification, terrain map update; of which
                    scan_to_points and on_scan_line are shown), TerrainPipeline::poll (the
                    CAN messages: zones from the map and their encoding), per scan

It writes table.md (the counts against issue #17's budgets, and an estimate of what they
mean on a Raspberry Pi 4-class board at a stated IPC and clock) and counts.json, and
prints the table. Exit status: 0 when the figures were produced (budgets are reported, not
enforced), 1 when valgrind or footingd failed or a function was never called, 2 for bad
usage.

  bench/instructions/run_instruction_budget.py build/host/platform/daemon/footingd \\
      --config build/demo/demo.yaml --replay build/demo/recording --out out/instructions

`--callgrind-out FILE` reads an existing callgrind output instead of running valgrind.
"""

import argparse
import json
import os
import re
import subprocess
import sys
import time
from pathlib import Path

# Issue #17's budgets, in instructions.
BUDGETS = {"segmented frame": 100e6, "frame decode": 3e6, "scan path": 1e6}

# The functions read from the callgrind output: a label, a regular expression matched
# against the demangled name (callgrind's fn= names carry the argument list), and the
# divisor (what the count is "per").
FUNCTIONS = [
    ("segmented frame", r"^footing::segmentation::FelzenszwalbSegmenter::segment\(", "call"),
    ("frame decode", r"^footing::hal::decode_frame\(", "call"),
    ("SCIP decode (HokuyoScanner::read_scan)", r"^footing::hal::hokuyo::HokuyoScanner::read_scan\(", "scan"),
    ("TerrainPipeline::on_scan", r"^footing::onboard_core::TerrainPipeline::on_scan\(", "scan"),
    ("  of which scan_to_points (3D points)", r"^footing::geometry::scan_to_points\(", "scan"),
    ("  of which on_scan_line (streaming classification)",
     r"^footing::pipeline::StreamingTerrainClassifier::on_scan_line\(", "scan"),
    ("  of which TerrainGrid::write (map update)", r"^footing::mapping::TerrainGrid::write\(", "scan"),
    ("CAN messages (TerrainPipeline::poll: zones + encoding)",
     r"^footing::onboard_core::TerrainPipeline::poll\(", "scan"),
]
SCAN_PATH = ["SCIP decode (HokuyoScanner::read_scan)", "TerrainPipeline::on_scan",
             "CAN messages (TerrainPipeline::poll: zones + encoding)"]


class BudgetError(Exception):
    pass


def parse_callgrind(path):
    """{function name: [calls, inclusive Ir]} summed over every call site in the file.

    Callgrind's format: `fn=`/`cfn=` lines name the current and the called function (with
    name compression: "(id) name" the first time, "(id)" after); a `calls=N ...` line is
    followed by one cost line "position Ir" that is the call's inclusive cost.
    """
    names = {}
    totals = {}
    ref = re.compile(r"^\((\d+)\)(?: (.*))?$")

    def name_of(text):
        m = ref.match(text)
        if not m:
            return text
        if m.group(2) is not None:
            names[m.group(1)] = m.group(2)
        return names.get(m.group(1), text)

    events = None
    callee = None
    pending_calls = None
    with open(path, encoding="utf-8", errors="replace") as f:
        for line in f:
            if line.startswith("events:"):
                events = line.split()[1:]
            elif line.startswith("fn="):
                name_of(line[3:].strip())
            elif line.startswith("cfn="):
                callee = name_of(line[4:].strip())
            elif line.startswith(("cfi=", "cfl=", "fl=", "fi=", "fe=", "ob=", "cob=")):
                continue
            elif line.startswith("calls="):
                pending_calls = int(line.split()[0][6:])
            elif pending_calls is not None:
                parts = line.split()
                ir = int(parts[1]) if len(parts) > 1 else 0
                entry = totals.setdefault(callee, [0, 0])
                entry[0] += pending_calls
                entry[1] += ir
                pending_calls = None
    if events is None or events[0] != "Ir":
        raise BudgetError(f"{path}: not a callgrind output with Ir as its first event")
    return totals


def find(totals, pattern):
    rx = re.compile(pattern)
    hits = [(n, v) for n, v in totals.items() if rx.search(n)]
    calls = sum(v[0] for _, v in hits)
    ir = sum(v[1] for _, v in hits)
    return calls, ir, [n for n, _ in hits]


def summary_counts(log_text):
    m = re.search(r"site=pipeline\.summary .*?scans=(\d+) .*?images=(\d+)", log_text)
    if not m:
        raise BudgetError("footingd printed no pipeline.summary line (see its log)")
    return int(m.group(1)), int(m.group(2))


def fmt_m(v):
    return f"{v / 1e6:.2f} M"


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog=__doc__.split("\n\n", 1)[1])
    ap.add_argument("footingd", help="the footingd binary (build/host/platform/daemon/footingd)")
    ap.add_argument("--config", default="build/demo/demo.yaml", help="footingd configuration (default %(default)s)")
    ap.add_argument("--replay", default="build/demo/recording", help="recording to replay (default %(default)s)")
    ap.add_argument("--out", default="out/instructions", help="output folder (default %(default)s)")
    ap.add_argument("--callgrind-out", help="read this callgrind output instead of running valgrind")
    ap.add_argument("--ipc", type=float, default=1.0,
                    help="instructions per cycle assumed for the estimate (default %(default)s)")
    ap.add_argument("--clock-ghz", type=float, default=1.5,
                    help="clock of the board in the estimate (default %(default)s: Raspberry Pi 4 B, Cortex-A72)")
    ap.add_argument("--segment-fps", type=float, default=10.0,
                    help="segmented frames per second for the core-share estimate (default %(default)s)")
    ap.add_argument("--camera-fps", type=float, default=30.0,
                    help="decoded frames per second for the core-share estimate (default %(default)s)")
    ap.add_argument("--scan-hz", type=float, default=40.0,
                    help="scans per second for the core-share estimate (default %(default)s, UTM-30LX)")
    a = ap.parse_args(argv)
    if a.ipc <= 0 or a.clock_ghz <= 0:
        ap.error("--ipc and --clock-ghz must be positive")

    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    cg_out = Path(a.callgrind_out) if a.callgrind_out else out / "callgrind.out"
    log_path = out / "footingd.log"
    cmd = ["valgrind", "--tool=callgrind", f"--callgrind-out-file={cg_out}",
           a.footingd, "--config", a.config, "--replay", a.replay, "--speed", "0"]
    elapsed = None
    if not a.callgrind_out:
        for p, what in ((a.footingd, "footingd binary"), (a.config, "configuration"), (a.replay, "recording")):
            if not os.path.exists(p):
                raise BudgetError(f"{p}: no such {what}")
        print("+", " ".join(cmd), flush=True)
        t0 = time.monotonic()
        r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, check=False)
        elapsed = time.monotonic() - t0
        log_path.write_text(r.stdout, encoding="utf-8")
        if r.returncode != 0:
            tail = "\n".join(r.stdout.splitlines()[-20:])
            raise BudgetError(f"valgrind/footingd exited {r.returncode}; log {log_path}:\n{tail}")
    log_text = log_path.read_text(encoding="utf-8") if log_path.exists() else ""
    scans, images = summary_counts(log_text) if log_text else (None, None)

    totals = parse_callgrind(cg_out)
    rows = {}
    for label, pattern, per in FUNCTIONS:
        calls, ir, matched = find(totals, pattern)
        if calls == 0 and not label.startswith("  "):
            raise BudgetError(f"{cg_out}: {label}: no call of a function matching {pattern}")
        rows[label] = {"calls": calls, "ir": ir, "per": per, "functions": matched}
    if scans is None:
        scans = rows["TerrainPipeline::on_scan"]["calls"]
    for r in rows.values():
        div = r["calls"] if r["per"] == "call" else scans
        r["per_unit"] = r["ir"] / div if div else 0.0
    scan_path = sum(rows[k]["per_unit"] for k in SCAN_PATH)

    ns_per_instr = 1.0 / (a.ipc * a.clock_ghz)  # ns
    def ms(ir):
        return ir * ns_per_instr / 1e6

    seg = rows["segmented frame"]["per_unit"]
    dec = rows["frame decode"]["per_unit"]
    lines = []
    lines.append("| what | calls | instructions, per call or scan | budget | count / budget | "
                 f"estimate on the board: ms (IPC {a.ipc:g}, {a.clock_ghz:g} GHz) |")
    lines.append("| --- | --- | --- | --- | --- | --- |")
    for label, _, per in FUNCTIONS:
        r = rows[label]
        budget = BUDGETS.get(label)
        ratio = f"{r['per_unit'] / budget:.2f}" if budget else ""
        bud = fmt_m(budget) if budget else ""
        unit = "per frame" if per == "call" else "per scan"
        lines.append(f"| {label.strip() if not label.startswith('  ') else '&nbsp;&nbsp;' + label.strip()} | "
                     f"{r['calls']} | {fmt_m(r['per_unit'])} {unit} | {bud} | {ratio} | {ms(r['per_unit']):.2f} |")
    lines.append(f"| **scan path** (read_scan + on_scan + poll) | {scans} scans | {fmt_m(scan_path)} per scan | "
                 f"{fmt_m(BUDGETS['scan path'])} | {scan_path / BUDGETS['scan path']:.2f} | {ms(scan_path):.2f} |")
    share_cam = (seg * a.segment_fps + dec * a.camera_fps) * ns_per_instr / 1e9
    share_scan = scan_path * a.scan_hz * ns_per_instr / 1e9
    text = "\n".join(lines) + "\n"
    text += (f"\nEstimate, not a measurement: the counts are x86-64 instructions (the build measured), "
             f"turned into time at an assumed {a.ipc:g} instructions per cycle and {a.clock_ghz:g} GHz "
             f"(a Raspberry Pi 4 B's Cortex-A72). On that board the camera thread at "
             f"{a.segment_fps:g} segmented and {a.camera_fps:g} decoded frames/s would use "
             f"{share_cam:.2f} core, the scan path at {a.scan_hz:g} scans/s {share_scan:.3f} core.\n")
    cmdline = " ".join(cmd) if not a.callgrind_out else f"(read {cg_out})"
    text += f"\nCommand: `{cmdline}`; {scans} scans, {images} images in footingd's summary"
    if elapsed is not None:
        text += f"; {elapsed:.0f} s under valgrind"
    text += ".\n"
    (out / "table.md").write_text(text, encoding="utf-8")
    (out / "counts.json").write_text(json.dumps({
        "scans": scans, "images": images, "ipc": a.ipc, "clock_ghz": a.clock_ghz,
        "rows": rows, "scan_path_per_scan": scan_path, "budgets": BUDGETS,
        "estimate_camera_thread_cores": share_cam, "estimate_scan_path_cores": share_scan,
        "command": cmd if not a.callgrind_out else None}, indent=2), encoding="utf-8")
    print(text, end="")
    print(f"wrote {out / 'table.md'} and {out / 'counts.json'}")
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main(sys.argv[1:]))
    except BudgetError as e:
        print(f"run_instruction_budget: {e}", file=sys.stderr)
        sys.exit(1)
