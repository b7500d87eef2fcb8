#!/usr/bin/python3
"""Why a class is over- or under-called: the points of footing-bench --segments' records
(segments_<s>.csv, docs/file-formats.md) sorted into the causes of their error.

  segment_diagnosis.py REPORT_DIR [SCENARIO ...]

Every wrongly labelled point of a Color segment (truth known) falls in exactly one cause:

  minority    its true class is not its segment's majority: the colour segment spans two
              materials and the point is in the smaller part (segmentation, not intensity)
  few         its segment has fewer than --min-points points: unknown, never classified
  abstained   the segment is its class's majority, classified, and rejected by the margin
  mixed       the segment is its class's majority and got another class, but the same
              classifier on the majority's points alone says the right class: the
              minority's points dragged the sum over
  model       the segment is its class's majority and its majority's points alone still
              get another class: the intensity model itself prefers the wrong class

An over-call (a point wrongly given class X) is put down to its segment: minority when X
is the segment's majority class (the point leaked into a segment of X), mixed when the
majority's points alone get their own class, model otherwise (few and abstained cannot
give a class).

Printed per scenario and over all: per true class the points and each cause's share
(under-calls), and per label the wrongly labelled points by cause (over-calls), then the
wrongly called points of each class by segment size and by mean range. Exit 1 when a file
is missing or malformed (the message names file and line).
"""
import argparse
import csv
import glob
import os
import sys

CLASSES = ["grass", "sand", "concrete", "metal"]
CAUSES = ["minority", "few", "abstained", "mixed", "model"]
SIZE_BINS = [(10, 20), (20, 50), (50, 100), (100, 300), (300, 1000), (1000, 10**9)]
RANGE_BINS = [(0.0, 1.0), (1.0, 2.0), (2.0, 3.0), (3.0, 4.0), (4.0, 99.0)]


def read(path):
    rows = []
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        need = ["points", "label", "pure_label", "mean_range_m"] + [f"truth_{c}" for c in CLASSES]
        missing = [c for c in need if c not in (reader.fieldnames or [])]
        if missing:
            sys.exit(f"{path}:1: missing column(s) {', '.join(missing)}")
        for row in reader:
            try:
                rows.append({
                    "points": int(row["points"]),
                    "truth": {c: int(row[f"truth_{c}"]) for c in CLASSES},
                    "label": row["label"],
                    "pure": row["pure_label"],
                    "range": float(row["mean_range_m"]),
                })
            except (ValueError, TypeError):
                sys.exit(f"{path}:{reader.line_num}: not a number")
    return rows


def analyse(rows, min_points):
    under = {c: {k: 0 for k in CAUSES + ["points", "right"]} for c in CLASSES}
    over = {c: {k: 0 for k in CAUSES + ["wrong", "labelled"]} for c in CLASSES}
    by_size = {c: [0] * len(SIZE_BINS) for c in CLASSES}   # over-called points by segment size
    by_range = {c: [0] * len(RANGE_BINS) for c in CLASSES}  # over-called points by mean range
    for r in rows:
        major = max(CLASSES, key=lambda c: r["truth"][c])
        for t in CLASSES:
            n = r["truth"][t]
            if n == 0:
                continue
            under[t]["points"] += n
            if r["label"] in CLASSES:
                over[r["label"]]["labelled"] += n
            if r["label"] == t:
                under[t]["right"] += n
                continue
            if t != major:
                cause = "minority"
            elif r["points"] < min_points:
                cause = "few"
            elif r["label"] == "unknown":
                cause = "abstained"
            elif r["pure"] == t:
                cause = "mixed"
            else:
                cause = "model"
            under[t][cause] += n
            if r["label"] in CLASSES:
                # An over-call is the segment's doing: its label is its majority's (the
                # point is a leaked minority), or the label is wrong for the majority too.
                if r["label"] == major:
                    seg_cause = "minority"
                elif r["pure"] == major:
                    seg_cause = "mixed"
                else:
                    seg_cause = "model"
                over[r["label"]][seg_cause] += n
                over[r["label"]]["wrong"] += n
                for i, (lo, hi) in enumerate(SIZE_BINS):
                    if lo <= r["points"] < hi:
                        by_size[r["label"]][i] += n
                for i, (lo, hi) in enumerate(RANGE_BINS):
                    if lo <= r["range"] < hi:
                        by_range[r["label"]][i] += n
    return under, over, by_size, by_range


def pct(a, b):
    return f"{100.0 * a / b:5.1f}" if b else "    -"


def report(name, rows, min_points):
    under, over, by_size, by_range = analyse(rows, min_points)
    print(f"== {name}: {len(rows)} segments")
    print("  under-calls: per true class, % of its points lost to each cause")
    print(f"  {'class':9} {'points':>8} {'recall':>6} " + " ".join(f"{c:>9}" for c in CAUSES))
    for t in CLASSES:
        u = under[t]
        if u["points"] == 0:
            continue
        print(f"  {t:9} {u['points']:8d} {pct(u['right'], u['points']):>6} " +
              " ".join(f"{pct(u[c], u['points']):>9}" for c in CAUSES))
    print("  over-calls: per label, points wrongly given it, % by cause")
    print(f"  {'label':9} {'labelled':>8} {'wrong':>6} {'prec':>6} " + " ".join(f"{c:>9}" for c in CAUSES))
    for t in CLASSES:
        o = over[t]
        if o["labelled"] == 0:
            continue
        prec = pct(o["labelled"] - o["wrong"], o["labelled"])
        print(f"  {t:9} {o['labelled']:8d} {o['wrong']:6d} {prec:>6} " +
              " ".join(f"{pct(o[c], o['wrong']):>9}" for c in CAUSES))
    print("  over-called points by segment size: " + "  ".join(f"{lo}-{hi if hi < 10**8 else ''}" for lo, hi in SIZE_BINS))
    for t in CLASSES:
        if over[t]["wrong"]:
            print(f"    {t:9} " + " ".join(f"{v:7d}" for v in by_size[t]))
    print("  over-called points by mean range (m): " + "  ".join(f"{lo:.0f}-{hi:.0f}" for lo, hi in RANGE_BINS))
    for t in CLASSES:
        if over[t]["wrong"]:
            print(f"    {t:9} " + " ".join(f"{v:7d}" for v in by_range[t]))


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 epilog="Exit status: 0 done, 1 a missing or malformed file (named), 2 usage.")
    ap.add_argument("report", help="a footing-bench --segments report directory")
    ap.add_argument("scenario", nargs="*", help="default: every segments_<s>.csv in it")
    ap.add_argument("--min-points", type=int, default=10, help="the batch pipeline's min_points (default 10)")
    a = ap.parse_args()
    files = ([os.path.join(a.report, f"segments_{s}.csv") for s in a.scenario] if a.scenario
             else sorted(glob.glob(os.path.join(a.report, "segments_*.csv"))))
    if not files:
        sys.exit(f"{a.report}: no segments_<s>.csv (run footing-bench with --segments)")
    every = []
    for f in files:
        if not os.path.exists(f):
            sys.exit(f"{f}: no such file")
        rows = read(f)
        report(os.path.basename(f)[len("segments_"):-len(".csv")], rows, a.min_points)
        every += rows
    if len(files) > 1:
        report("all", every, a.min_points)


if __name__ == "__main__":
    main()
