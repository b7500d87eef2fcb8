#!/usr/bin/python3
"""The Intensity segmenter's delta swept on the bench, against the Laser segmenter.

  intensity_sweep.py BENCH --out DIR [--scenario NAME|FILE.yaml ...] [--delta 0.05,0.1,...]
                     [--duration S] [--jobs N] [--label TEXT] [-- EXTRA footing-bench ARGS]

For every scenario runs BENCH (build/host/bench/hil/footing-bench) once per delta with
`--segmenter intensity --classifier likelihood --intensity-delta D` (the first delta's
run also with `--segmenter laser`), `--no-figures`, each into DIR/<scenario>/<label>d<D>,
and reads the runs' metrics.csv (docs/file-formats.md, "Bench class scores"). Arguments
after `--` go to every run (e.g. `-- --intensity-smooth 0,0` or `-- --intensity-linkage
points`). Prints one Markdown table: per scenario the Laser row, then one row per delta:
accuracy, unknown points (share of the scored points), precision/recall per class ("-"
where the class is neither in the truth nor labelled: confusion.csv), segments per sweep, median segment
size and the size of the segment the median point is in. Runs whose metrics.csv already
exists are not repeated (delete DIR to measure again).

Exit status: 0 done, 1 a run failed or its metrics.csv is unreadable, 2 usage.
"""
import argparse
import concurrent.futures
import csv
import os
import subprocess
import sys

CLASSES = ["grass", "sand", "concrete", "metal"]
DEFAULT_SCENARIOS = ["sidewalk1", "sidewalk2", "outdoor1", "outdoor2", "outdoor3",
                     "bench/hil/scenes/wet_path.yaml"]


def scenario_dir_name(s):
    return os.path.splitext(os.path.basename(s))[0]


def run(bench, scenario, delta, with_laser, out, duration, extra):
    metrics = os.path.join(out, "metrics.csv")
    if os.path.exists(metrics):
        return metrics, None
    cmd = [bench, "--scenario", scenario, "--segmenter", "intensity", "--classifier", "likelihood",
           "--intensity-delta", delta, "--duration", duration, "--no-figures", "--report", out] + extra
    if with_laser:
        cmd[3:3] = ["--segmenter", "laser"]
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, check=False)
    except OSError as e:
        return None, f"{bench}: {e.strerror}"
    if p.returncode != 0:
        return None, f"{' '.join(cmd)}: exit {p.returncode}\n{p.stderr.strip()}"
    return metrics, None


def read_present(path):
    """(segmenter, classifier) -> the classes in the truth or among the labels (confusion.csv)."""
    present = {}
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        for row in reader:
            try:
                key = (row["segmenter"], row["classifier"])
                s = present.setdefault(key, set())
                if any(int(row[k]) for k in row if k.startswith("label_")):
                    s.add(row["truth"])
                for c in CLASSES:
                    if int(row[f"label_{c}"]):
                        s.add(c)
            except (KeyError, TypeError, ValueError):
                sys.exit(f"{path}:{reader.line_num}: a missing column or not a number")
    return present


def read_rows(path):
    rows = {}
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        for row in reader:
            try:
                float(row["accuracy"])
                int(row["points"])
            except (KeyError, TypeError, ValueError):
                sys.exit(f"{path}:{reader.line_num}: a missing column or not a number")
            rows[(row["segmenter"], row["classifier"])] = row
    present = read_present(os.path.join(os.path.dirname(path), "confusion.csv"))
    for key, row in rows.items():
        row["present"] = present.get(key, set(CLASSES))
    return rows


def cells(row, classes):
    points = int(row["points"])
    out = [f"{100 * float(row['accuracy']):.1f} %",
           f"{100 * int(row['unknown']) / points:.1f} %" if points else "-"]
    for c in classes:
        if c not in row["present"]:
            out.append("-")
        else:
            out.append(f"{float(row[f'precision_{c}']):.2f} / {float(row[f'recall_{c}']):.2f}")
    out += [row.get("segments_per_sweep", "") or "-", row.get("segment_median_points", "") or "-",
            row.get("segment_point_median_points", "") or "-"]
    return out


def main():
    argv = sys.argv[1:]
    extra = []
    if "--" in argv:
        i = argv.index("--")
        argv, extra = argv[:i], argv[i + 1:]
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("bench", help="footing-bench executable")
    ap.add_argument("--out", required=True, help="directory for the runs' reports")
    ap.add_argument("--scenario", action="append", help="repeatable; default: the five built-in and wet_path")
    ap.add_argument("--delta", default="0.05,0.1,0.15,0.2,0.3,0.5", help="comma-separated, ln units")
    ap.add_argument("--duration", default="6", help="simulated seconds per run")
    ap.add_argument("--jobs", type=int, default=2, help="runs at once")
    ap.add_argument("--label", default="", help="prefix of the run directories (for variants)")
    a = ap.parse_args(argv)
    scenarios = a.scenario or DEFAULT_SCENARIOS
    deltas = [d.strip() for d in a.delta.split(",") if d.strip()]
    try:
        for d in deltas:
            if not 0 <= float(d) <= 10:
                raise ValueError
    except ValueError:
        ap.error(f"--delta: '{a.delta}': comma-separated numbers in 0..10")
    jobs = {}
    with concurrent.futures.ThreadPoolExecutor(max_workers=max(1, a.jobs)) as pool:
        for s in scenarios:
            for k, d in enumerate(deltas):
                out = os.path.join(a.out, scenario_dir_name(s), f"{a.label}d{d}")
                jobs[(s, d)] = pool.submit(run, a.bench, s, d, k == 0, out, a.duration, extra)
    failed = False
    results = {}
    for key, fut in jobs.items():
        metrics, err = fut.result()
        if err:
            print(err, file=sys.stderr)
            failed = True
        else:
            results[key] = read_rows(metrics)
    if failed:
        return 1
    print(f"footing-bench --duration {a.duration} --classifier likelihood {' '.join(extra)}".rstrip())
    print()
    print("| scenario | segmenter | delta (ln) | accuracy | unknown | "
          + " | ".join(f"{c} P / R" for c in CLASSES) + " | segments / sweep | median size | median point's segment |")
    print("|" + "---|" * (5 + len(CLASSES) + 3))
    for s in scenarios:
        first = results[(s, deltas[0])]
        name = scenario_dir_name(s)
        if ("laser", "likelihood") in first:
            print(f"| {name} | laser | - | " + " | ".join(cells(first[("laser", "likelihood")], CLASSES)) + " |")
        for d in deltas:
            row = results[(s, d)][("intensity", "likelihood")]
            print(f"| {name} | intensity | {d} | " + " | ".join(cells(row, CLASSES)) + " |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
