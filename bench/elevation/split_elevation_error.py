#!/usr/bin/env python3
"""Splits the terrain map's elevation error by the truth's negotiability class.

Reads a bench map-layer dump (footing-bench --report DIR writes DIR/maplayers_<scenario>.csv:
x_m,y_m,elevation_m,truth_height_m,...,truth_negotiability; the final map, observed cells)
and prints, per truth class, the cells, the RMSE and the mean of elevation - truth, and the
share of the total squared error. Cells with an empty or non-finite elevation are counted
and skipped.
"""
import argparse
import csv
import math
import sys

NAMES = {"0": "unknown", "1": "free", "2": "rough", "3": "obstacle", "4": "gap"}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("maplayers", help="maplayers_<scenario>.csv from footing-bench --report")
    a = ap.parse_args()
    by: dict[str, list[float]] = {}
    skipped = 0
    try:
        with open(a.maplayers, newline="") as f:
            for line, row in enumerate(csv.DictReader(f), start=2):
                try:
                    e = float(row["elevation_m"]) - float(row["truth_height_m"])
                except (KeyError, TypeError, ValueError) as err:
                    print(f"{a.maplayers}:{line}: elevation_m/truth_height_m: {err}", file=sys.stderr)
                    return 1
                if not math.isfinite(e):
                    skipped += 1
                    continue
                by.setdefault(row.get("truth_negotiability", "?"), []).append(e)
    except OSError as err:
        print(f"{a.maplayers}: {err}", file=sys.stderr)
        return 1
    total = sum(x * x for v in by.values() for x in v)
    n = sum(len(v) for v in by.values())
    print("truth_negotiability,cells,rmse_m,mean_m,share_of_squared_error")
    for k in sorted(by):
        v = by[k]
        sq = sum(x * x for x in v)
        print(f"{NAMES.get(k, k)},{len(v)},{math.sqrt(sq / len(v)):.4f},{sum(v) / len(v):.4f},"
              f"{sq / total if total > 0 else 0.0:.3f}")
    if n:
        print(f"all,{n},{math.sqrt(total / n):.4f},{sum(x for v in by.values() for x in v) / n:.4f},1.000")
    if skipped:
        print(f"skipped {skipped} cells without a finite elevation", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
