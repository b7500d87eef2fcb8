#!/usr/bin/python3
"""Per-object classification time of footing's RandomForest against sklearn's
predict_proba, for the paper's tree counts (10, 100, 200), on the same forests and rows.

    bench/objects/forest_speed.py build/host/perception/objects-tools/footing-object-forest

Writes a seeded synthetic table (tests/perception_objects/synthetic_objects.py, 500 rows
per class), trains each forest with footing_train_objects.py's settings (seed 1), times
sklearn's predict_proba one row per call (how the robot classifies an object when its
cluster is complete; n_jobs=1) on --rows rows, writes the forest file and runs
footing-object-forest on every row (--repeat passes), then prints both times and their
ratio. Both run one after the other on the same machine: the ratio is what compares.
"""
import argparse
import os
import re
import subprocess
import sys
import tempfile

here = os.path.dirname(os.path.abspath(__file__))
root = os.path.dirname(os.path.dirname(here))
sys.path.insert(0, os.path.join(root, "tests", "perception_objects"))
sys.path.insert(0, os.path.join(root, "perception", "objects", "tools"))
import footing_train_objects as trainer  # noqa: E402
import synthetic_objects  # noqa: E402


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("tool", help="footing-object-forest")
    p.add_argument("--rows", type=int, default=300, help="rows timed one by one with sklearn (default 300)")
    p.add_argument("--repeat", type=int, default=20, help="footing-object-forest passes over the table (default 20)")
    a = p.parse_args()
    with tempfile.TemporaryDirectory() as d:
        table = os.path.join(d, "objects.csv")
        synthetic_objects.write_table(table, 500, seed=19)
        args = trainer.parse_args(["--features-csv", table])
        names, X, y, _ = trainer.read_table(table, args.ignore)
        print(f"{len(y)} rows, {len(names)} features")
        print(f"{'trees':>5s} {'nodes':>7s} {'depth':>5s} {'sklearn us/object':>18s} {'footing us/object':>18s} {'ratio':>7s}")
        for trees in (10, 100, 200):
            clf = trainer.make_forest(trees, args).fit(X, y)
            sk_us = 1e6 * trainer.per_row_seconds(clf, X, a.rows)
            model = os.path.join(d, f"f{trees}.ftrf")
            with open(model, "wb") as f:
                f.write(trainer.forest_bytes(clf, names, len(y), args.seed, float("nan"), "forest_speed.py"))
            out = subprocess.run([a.tool, "--model", model, "--features", table, "--repeat", str(a.repeat)],
                                 capture_output=True, text=True, check=True).stdout
            ours = float(re.search(r"classification: ([0-9.]+) us per object", out).group(1))
            nodes = sum(e.tree_.node_count for e in clf.estimators_)
            depth = max(e.tree_.max_depth for e in clf.estimators_)
            print(f"{trees:5d} {nodes:7d} {depth:5d} {sk_us:18.1f} {ours:18.3f} {sk_us / ours:7.0f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
