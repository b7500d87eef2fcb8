#!/usr/bin/python3
"""Converts footing-world-scan --out steps into a readings CSV for the intensity tools.

Keeps the steps the bench scores (the scan window AFRT +- 128 steps, i.e. the camera's
field of view) whose return is a distance inside the trained range, and groups them into
ground-truth segments: within one scan, each run of consecutive steps on one material,
cut into pieces of at most --segment-size steps (the segmenters' job done perfectly).

Output columns: range_m,intensity,material,incidence_rad,segment (docs/file-formats.md,
plus a segment id). Used by bench/intensity/run_incidence_experiment.sh.
"""
import argparse
import sys

MATERIALS = {"grass", "sand", "concrete", "metal"}


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--steps", required=True, help="footing-world-scan --out CSV")
    p.add_argument("--out", required=True, help="readings CSV to write")
    p.add_argument("--tag", default="s", help="prefix of the segment ids (e.g. the scenario)")
    p.add_argument("--segment-size", type=int, default=20, help="longest segment in steps (default 20)")
    p.add_argument("--first-step", type=int, default=540 - 128, help="first step kept (default 412)")
    p.add_argument("--last-step", type=int, default=540 + 128, help="last step kept (default 668)")
    p.add_argument("--min-range", type=float, default=0.3, help="shortest range kept in m (default 0.3)")
    p.add_argument("--max-range", type=float, default=5.0, help="longest range kept in m (default 5.0)")
    p.add_argument("--t-min", type=float, default=-1.0, help="keep scans from this time on (s)")
    p.add_argument("--t-max", type=float, default=1e30, help="keep scans before this time (s)")
    a = p.parse_args()

    kept = 0
    segments = 0
    with open(a.steps) as f, open(a.out, "w") as out:
        header = f.readline().strip().split(",")
        col = {name: i for i, name in enumerate(header)}
        for need in ("t_s", "step", "range_mm_or_code", "intensity", "truth", "incidence_rad"):
            if need not in col:
                sys.exit(f"scan_to_readings: {a.steps}: no column {need}")
        out.write("range_m,intensity,material,incidence_rad,segment\n")
        last_key = None  # (scan, step, material) of the previous kept step
        run = 0
        scan = 0
        prev_step = -1
        for line in f:
            v = line.rstrip("\n").split(",")
            step = int(v[col["step"]])
            if step <= prev_step:  # t_s is each step's own time; a scan starts at step 0
                scan += 1
            prev_step = step
            t = float(v[col["t_s"]])
            if not (a.t_min <= t < a.t_max):
                continue
            if not (a.first_step <= step <= a.last_step):
                continue
            code = int(v[col["range_mm_or_code"]])
            mat = v[col["truth"]]
            if code < 23 or mat not in MATERIALS:
                last_key = None
                continue
            r = code * 0.001
            if not (a.min_range <= r <= a.max_range):
                last_key = None
                continue
            # Same segment: same scan, the next step, same material, room left.
            if not (last_key and last_key[0] == scan and last_key[1] == step - 1 and last_key[2] == mat
                    and run < a.segment_size):
                segments += 1
                run = 0
            run += 1
            last_key = (scan, step, mat)
            out.write(f"{r:.3f},{v[col['intensity']]},{mat},{v[col['incidence_rad']]},{a.tag}{segments}\n")
            kept += 1
    print(f"scan_to_readings: {a.out}: {kept} readings in {segments} segments", file=sys.stderr)


if __name__ == "__main__":
    main()
