#!/usr/bin/python3
"""object_metrics.py: the object classifier's scores per scenario (issue 19), from the
tables footing-bench --object-features writes (docs/file-formats.md, "Object features CSV").

For each scenario in the tables:
  accuracy_cv        10-fold stratified cross-validation (shuffled, seeded) on that
                     scenario's rows: seed 003's protocol (93.6 % there);
  accuracy_cv_objects the same with whole objects kept in one fold (GroupKFold on the
                     object index; unknown rows grouped by sweep): a row's object is never
                     both trained on and tested, which rows of one object seen in many
                     sweeps otherwise are;
  accuracy_heldout   a forest trained on every other scenario's rows, tested on this one
                     (other objects, other places; empty with one scenario);
  min_class_recall   the smallest recall of the six object classes (post..rock) present in
                     the scenario, in accuracy_cv's predictions; unknown (clusters of
                     ground or grass returns) is scored too but not in the minimum.
Writes OUT_DIR/object_metrics.csv with the columns
  scenario,rows,accuracy_cv,accuracy_cv_objects,accuracy_heldout,min_class_recall,min_class
and OUT_DIR/object_classes.csv (scenario,protocol,class,rows,recall,precision), and
prints both. Uses footing_train_objects.py's reader and forest (--trees, --seed as there).

Usage: object_metrics.py --features-csv A.csv [B.csv ...] --out DIR [--trees 100] [--seed 1]
Runs with Debian's /usr/bin/python3 and python3-sklearn.
"""
import argparse
import csv
import os
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "perception", "objects", "tools"))
import footing_train_objects as fto  # noqa: E402

OBJECT_CLASSES = [1, 2, 3, 4, 5, 6]


def scores(y, pred):
    out = []
    for c in sorted(set(y.tolist())):
        tp = int(np.sum((y == c) & (pred == c)))
        n_true = int(np.sum(y == c))
        n_pred = int(np.sum(pred == c))
        out.append((c, n_true, tp / n_true if n_true else float("nan"), tp / n_pred if n_pred else 0.0))
    return out


def main(argv):
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0],
                                formatter_class=argparse.RawDescriptionHelpFormatter, epilog=__doc__)
    p.add_argument("--features-csv", nargs="+", required=True, metavar="FILE.csv")
    p.add_argument("--out", required=True, metavar="DIR")
    p.add_argument("--trees", type=int, default=100)
    p.add_argument("--folds", type=int, default=10)
    p.add_argument("--seed", type=int, default=1)
    p.add_argument("--jobs", type=int, default=1)
    a = p.parse_args(argv)
    from sklearn.model_selection import GroupKFold, StratifiedKFold, cross_val_predict

    try:
        names, X, y, groups = fto.read_tables(a.features_csv, fto.DEFAULT_IGNORE.split(","), None)
    except fto.InputError as e:
        print(f"object_metrics.py: {e}", file=sys.stderr)
        return 1
    for col in ("scenario", "object", "sweep"):
        if col not in groups:
            print(f"object_metrics.py: {a.features_csv[0]}: no '{col}' column (footing-bench --object-features "
                  "writes it)", file=sys.stderr)
            return 1
    scen = np.array(groups["scenario"])
    obj = np.array([o if o != "-1" else "u" + s for o, s in zip(groups["object"], groups["sweep"])])
    fa = argparse.Namespace(max_depth=None, max_features="sqrt", min_samples_leaf=1, seed=a.seed, jobs=a.jobs)
    os.makedirs(a.out, exist_ok=True)
    rows, class_rows = [], []
    for s in sorted(set(scen.tolist())):
        m = scen == s
        Xs, ys = X[m], y[m]
        counts = np.bincount(ys, minlength=len(fto.CLASSES))
        folds = min(a.folds, int(min(c for c in counts if c > 0)))
        if folds < 2:
            print(f"object_metrics.py: {s}: a class has fewer than 2 rows; no cross-validation", file=sys.stderr)
            continue
        cv = StratifiedKFold(n_splits=folds, shuffle=True, random_state=a.seed)
        pred = cross_val_predict(fto.make_forest(a.trees, fa), Xs, ys, cv=cv)
        acc_cv = float(np.mean(pred == ys))
        per = scores(ys, pred)
        objs = obj[m]
        ng = len(set(objs.tolist()))
        if ng >= 2:
            pred_g = cross_val_predict(fto.make_forest(a.trees, fa), Xs, ys, cv=GroupKFold(n_splits=min(a.folds, ng)),
                                       groups=objs)
            acc_g = float(np.mean(pred_g == ys))
            per_g = scores(ys, pred_g)
        else:
            acc_g, per_g = float("nan"), []
        acc_h, per_h = float("nan"), []
        if np.any(~m):
            clf = fto.make_forest(a.trees, fa).fit(X[~m], y[~m])
            pred_h = clf.predict(Xs)
            acc_h = float(np.mean(pred_h == ys))
            per_h = scores(ys, pred_h)
        recalls = [(r, c) for c, n, r, _ in per if c in OBJECT_CLASSES and n > 0]
        min_r, min_c = min(recalls) if recalls else (float("nan"), 0)
        rows.append([s, int(m.sum()), acc_cv, acc_g, acc_h, min_r, fto.CLASSES[min_c] if recalls else ""])
        for proto, pr in (("cv", per), ("cv_objects", per_g), ("heldout", per_h)):
            for c, n, r, pc in pr:
                class_rows.append([s, proto, fto.CLASSES[c], n, r, pc])

    def f(x):
        return "" if isinstance(x, float) and np.isnan(x) else (f"{x:.4f}" if isinstance(x, float) else x)

    with open(os.path.join(a.out, "object_metrics.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["scenario", "rows", "accuracy_cv", "accuracy_cv_objects", "accuracy_heldout", "min_class_recall",
                    "min_class"])
        for r in rows:
            w.writerow([f(x) for x in r])
    with open(os.path.join(a.out, "object_classes.csv"), "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["scenario", "protocol", "class", "rows", "recall", "precision"])
        for r in class_rows:
            w.writerow([f(x) for x in r])
    print(f"{'scenario':14s} {'rows':>6s} {'cv':>7s} {'cv_obj':>7s} {'heldout':>7s}  min class recall")
    for r in rows:
        print(f"{r[0]:14s} {r[1]:6d} {100 * r[2]:6.2f}% {100 * r[3]:6.2f}% {100 * r[4]:6.2f}%  {r[5]:.3f} ({r[6]})")
    print(f"{'scenario':14s} {'protocol':10s} {'class':8s} {'rows':>6s} {'recall':>7s} {'precision':>9s}")
    for r in class_rows:
        print(f"{r[0]:14s} {r[1]:10s} {r[2]:8s} {r[3]:6d} {r[4]:7.3f} {r[5]:9.3f}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
