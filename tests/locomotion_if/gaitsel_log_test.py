#!/usr/bin/python3
"""footing-gaitsel on a candump log: a scripted walk from loco_dbc_peer scenario.

  gaitsel_log_test.py <loco_dbc_peer> <footing-gaitsel> <scratch dir>

Checks the printed decisions (confirmed switch to concrete, planned switch to sand,
flicker ignored, fallback on silence, dwell before leaving it), the counters in the
summary, the line-numbered error for a malformed line, and the usage errors; and on
loco_dbc_peer scenario-shape (footing-terrain-2) the high step before a kerb and the stop
before a gap.
"""
import os
import re
import subprocess
import sys


def run(*args, stdin=None):
    return subprocess.run(list(args), capture_output=True, text=True, input=stdin)


def main():
    peer, tool, scratch = sys.argv[1:4]
    failures = []

    def check(cond, what):
        if not cond:
            failures.append(what)

    scenario = run(peer, "scenario").stdout
    log = os.path.join(scratch, "gaitsel_scenario.log")
    with open(log, "w") as f:
        f.write(scenario)
    bad_log = os.path.join(scratch, "gaitsel_scenario_bad.log")
    lines = scenario.splitlines(keepends=True)
    with open(bad_log, "w") as f:
        f.writelines(lines[:3] + ["(1.05) vcan0 12G#00\n"] + lines[3:])

    r = run(tool, "--log", log)
    check(r.returncode == 0, f"clean log: exit {r.returncode}, stderr {r.stderr}")
    out = r.stdout
    changes = re.findall(r"^(\d+\.\d+) gait (\w+) class=(\w+) reason=(\w+).* CHANGED$", out, re.M)
    check([c[2:4] for c in changes] == [("concrete", "switched"), ("sand", "planned_switch"),
                                        ("fallback", "no_heartbeat"), ("sand", "switched")],
          f"gait changes {changes}")
    if len(changes) == 4:
        check(changes[0][0] == "1.401", f"concrete adopted at {changes[0][0]}, expected 1.401 (confirm 300 ms)")
        check(changes[1][0] == "2.604", f"planned switch at {changes[1][0]}, expected 2.604 (0.24 m < stride)")
        check(changes[2][0] == "4.900", f"fallback at {changes[2][0]}, expected 4.900 (250 ms timeout)")
        check(changes[3][0] == "5.900", f"fallback left at {changes[3][0]}, expected 5.900 (1 s dwell)")
    check("class=grass" not in out, "flicker to grass was adopted")
    check(re.search(r"rx TerrainZones ctr=\d+ bad_crc", out) is not None, "corrupted frame not reported")
    check(re.search(r"rx TerrainZones ctr=\d+ repeated near=sand", out) is not None, "repeated frame not reported")
    check(re.search(r"rx TerrainChange ctr=\d+ accepted distance=0\.240m sigma=0\.020m current=concrete:90 "
                    r"next=sand:85", out) is not None, "TerrainChange not printed")
    check(re.search(r"rx PerceptionStatus ctr=\d+ accepted state=ok laser=ok tilt=ok camera=ok can=ok "
                    r"latency=140ms", out) is not None, "PerceptionStatus not printed")
    check("TerrainZones accepted=54 syncing=2 lost=0 repeated=1 out_of_sequence=0 wrong_length=0 bad_crc=1 "
          "invalid_value=0 timeouts=1" in r.stderr, f"zones counters: {r.stderr}")
    check("0 malformed" in r.stderr, "malformed count missing")

    r = run(tool, "--log", bad_log, "--quiet-frames")
    check(r.returncode == 1, f"bad log: exit {r.returncode}")
    check(f"{bad_log}:4: not a candump log line" in r.stderr, f"no line number: {r.stderr}")
    check("1 malformed" in r.stderr, "malformed line not counted")
    check(" rx " not in r.stdout, "--quiet-frames printed frames")

    r = run(tool, "--log", "-", "--quiet-frames", stdin=scenario)
    check(r.returncode == 0 and "planned_switch" in r.stdout, "stdin log")

    check(run(tool, "--help").returncode == 0 and "--log FILE" in run(tool, "--help").stdout, "--help")
    check(run(tool).returncode == 2, "no arguments: exit 2")
    check(run(tool, "--log", log, "--can", "vcan0").returncode == 2, "both sources: exit 2")
    check(run(tool, "--log", log, "--base-id", "7FF").returncode == 2, "bad base id: exit 2")
    r = run(tool, "--log", os.path.join(scratch, "does-not-exist.log"))
    check(r.returncode == 1 and "cannot read" in r.stderr, "missing file")
    r = run(tool, "--can", "footingnosuch0")
    check(r.returncode == 1 and "footingnosuch0" in r.stderr, f"--can on a missing interface: {r.stderr}")
    # A different base id: our frames are then foreign.
    r = run(tool, "--log", log, "--base-id", "300", "--quiet-frames")
    check(f"{len(lines)} frames not ours" in r.stderr, f"base id ignored: {r.stderr}")
    check("reason=switched" not in r.stdout, "foreign frames were acted on")

    # footing-terrain-2: a kerb (high step, held while the hind feet cross), then a gap (stop).
    shape_log = os.path.join(scratch, "gaitsel_shape.log")
    with open(shape_log, "w") as f:
        f.write(run(peer, "scenario-shape").stdout)
    r = run(tool, "--log", shape_log)
    check(r.returncode == 0, f"shape log: exit {r.returncode}, stderr {r.stderr}")
    gaits = re.findall(r"^(\d+\.\d+) gait (\w+) class=\w+ reason=(\w+).* shape=(\w+)", r.stdout, re.M)
    order = []
    for t, gait, reason, shape in gaits:
        if not order or order[-1][1] != gait:
            order.append((t, gait, reason, shape))
    check([(g, why) for _, g, why, _ in order] == [("crawl", "no_heartbeat"), ("trot", "steady"),
                                                   ("high_step", "step_ahead"), ("trot", "steady"),
                                                   ("stand", "gap_ahead")], f"shape gait order {order}")
    if len(order) == 5:
        check(order[2][0] == "2.503", f"high step at {order[2][0]}, expected 2.503 (kerb in the mid band at 2.5)")
        check(order[3][0] == "6.001", f"high step left at {order[3][0]}, expected 6.001 (3 s after the kerb)")
        check(order[4][0] == "7.003", f"stop at {order[4][0]}, expected 7.003 (gap in the mid band at 7.0)")
    check(re.search(r"step=0\.160m .*shape=high_step", r.stdout) is not None, "high step not sized for 0.12 m")
    check(re.search(r"rx TerrainShapeMid ctr=\d+ accepted left=free:up=0\.120m,down=0\.010m,slope=2deg", r.stdout)
          is not None, "TerrainShapeMid not printed")
    check(re.search(r"rx TerrainHazard ctr=\d+ accepted kind=gap distance=1\.000m searched=3\.000m height=unknown",
                    r.stdout) is not None, "TerrainHazard not printed")
    check("TerrainHazard accepted=65 syncing=1" in r.stderr, f"hazard counters: {r.stderr}")
    # The terrain-1 walk prints no shape verdict (old sender, class-only behaviour).
    check(" shape=" not in out, "shape verdict printed for a terrain-1 log")
    # --shape-required on the terrain-1 walk: never leaves the fallback.
    r = run(tool, "--log", log, "--quiet-frames", "--shape-required")
    check("gait trot" not in r.stdout and "shape=unknown" in r.stdout, "--shape-required: fast gait without shape")

    for f in failures:
        print("FAIL", f)
    print(f"footing-gaitsel log test: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
