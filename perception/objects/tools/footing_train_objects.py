#!/usr/bin/python3
"""footing_train_objects.py: object feature tables -> the object classifier's random forest
(issue 19; seed 003, chapter 6).

Trains sklearn's RandomForestClassifier (seeded, so the same rows give the same forest),
reports the cross-validated accuracy and each class's recall and precision for every tree
count of --trees (the paper compares 10, 100 and 200), and writes the forest of --model-trees
trees, trained on every row, as the object forest file the robot's RandomForest reads
(docs/file-formats.md, "Object forest file").

The CSV: lines starting with '#' are skipped; the first other line is the header. Column
`class` holds the object class names of footing::ObjectClass (unknown, post, trunk, bush,
bench, wall, rock); the columns of --ignore (scenario, run, ... : labels of where a row
comes from) are not features, and --group-by names one of them to cross-validate by whole
groups (no scenario both in training and test folds); every other column is a feature, a
finite number, unless --features lists the ones to use. The forest stores the feature
names; footing-object-forest and the robot find the columns by name.

Runs with Debian's /usr/bin/python3 and its python3-sklearn (1.2) and numpy.
"""
import argparse
import csv
import math
import struct
import sys
import time
import zlib

import numpy as np

CLASSES = ["unknown", "post", "trunk", "bush", "bench", "wall", "rock"]  # ObjectClass numbers
FORMAT_VERSION = 1
MAX_TREES = 1000
MAX_TREE_NODES = 1_000_000
MAX_TREE_DEPTH = 64
MAX_FEATURES = 256
MAX_NOTE_BYTES = 4096
LEAF_FEATURE = 0xFFFF
NODE_DTYPE = np.dtype([("feature", "<u2"), ("threshold", "<f4"), ("left", "<u4"), ("right", "<u4")])  # 14 bytes
DEFAULT_IGNORE = "scenario,run,sweep,cluster,object,purity,id,stamp_ns"


class InputError(Exception):
    """A bad input file: the message names the file, the line and the field."""


def read_table(path, ignore, wanted=None):
    """Returns (feature names, X float32 rows x features, y ObjectClass numbers, groups dict
    column -> list of str)."""
    try:
        f = open(path, newline="")
    except OSError as e:
        raise InputError(f"{path}: cannot open: {e.strerror}")
    with f:
        header = None
        names, columns, group_cols = [], [], {}
        rows, y = [], []
        for line_no, line in enumerate(f, start=1):
            s = line.strip()
            if not s or s.startswith("#"):
                continue
            fields = [x.strip() for x in s.split(",")]  # no quoting, as footing-object-forest reads it
            if header is None:
                header = fields
                if "class" not in header:
                    raise InputError(f"{path}: {line_no}: header has no 'class' column")
                if len(set(header)) != len(header):
                    raise InputError(f"{path}: {line_no}: a column name appears twice in the header")
                if wanted:
                    for w in wanted:
                        if w not in header:
                            raise InputError(f"{path}: {line_no}: header has no column '{w}' (--features)")
                    names = list(wanted)
                else:
                    names = [h for h in header if h != "class" and h not in ignore]
                if not names:
                    raise InputError(f"{path}: {line_no}: no feature columns")
                columns = [header.index(n) for n in names]
                group_cols = {h: [] for h in header if h in ignore}
                class_col = header.index("class")
                continue
            if len(fields) != len(header):
                raise InputError(f"{path}: {line_no}: {len(fields)} fields, the header has {len(header)}")
            c = fields[class_col]
            if c not in CLASSES:
                raise InputError(f"{path}: {line_no}: field 'class': '{c}' is no object class ({', '.join(CLASSES)})")
            values = []
            for n, col in zip(names, columns):
                try:
                    v = float(fields[col])
                except ValueError:
                    raise InputError(f"{path}: {line_no}: field '{n}': '{fields[col]}' is not a number")
                if not math.isfinite(v):
                    raise InputError(f"{path}: {line_no}: field '{n}': '{fields[col]}' is not finite "
                                     "(sklearn 1.2's forest cannot use missing values)")
                values.append(v)
            rows.append(values)
            y.append(CLASSES.index(c))
            for h in group_cols:
                group_cols[h].append(fields[header.index(h)])
        if header is None:
            raise InputError(f"{path}: no header line")
    # sklearn's forests work on float32 (as footing's RandomForest does): convert once here.
    X = np.array(rows, dtype=np.float64).reshape(len(rows), len(names)).astype(np.float32)
    return names, X, np.array(y, dtype=np.int64), group_cols


def read_tables(paths, ignore, wanted):
    names, Xs, ys, groups = None, [], [], {}
    for p in paths:
        n, X, y, g = read_table(p, ignore, wanted)
        if names is None:
            names, groups = n, {k: [] for k in g}
        elif n != names:
            raise InputError(f"{p}: feature columns {n} differ from {paths[0]}'s {names}")
        for k in groups:
            groups[k] += g.get(k, [""] * len(y))
        Xs.append(X)
        ys.append(y)
    return names, np.concatenate(Xs), np.concatenate(ys), groups


def largest_float32_not_above(t):
    """sklearn compares the float32 feature x with a float64 threshold t: for a float32 x,
    x <= t exactly when x <= the largest float32 not above t."""
    f = np.float32(t)
    if float(f) > t:
        f = np.nextafter(f, np.float32(-np.inf))
    return f


def forest_bytes(clf, names, training_rows, seed, cv_accuracy, note):
    classes = [int(c) for c in clf.classes_]
    k = len(classes)
    if len(clf.estimators_) > MAX_TREES:
        raise ValueError(f"{len(clf.estimators_)} trees, the file holds at most {MAX_TREES}")
    note_b = note.encode("utf-8")[:MAX_NOTE_BYTES]
    payload = bytearray()
    payload += struct.pack("<BBHIIId", k, 0, len(names), len(clf.estimators_), training_rows, seed, cv_accuracy)
    payload += struct.pack("<H", len(note_b)) + note_b
    payload += bytes(classes)
    for n in names:
        b = n.encode("ascii")
        payload += struct.pack("<B", len(b)) + b
    for t, est in enumerate(clf.estimators_):
        tree = est.tree_
        n = tree.node_count
        if n > MAX_TREE_NODES or tree.max_depth > MAX_TREE_DEPTH:
            raise ValueError(f"tree {t}: {n} nodes, depth {tree.max_depth}; the file holds at most "
                             f"{MAX_TREE_NODES} nodes and depth {MAX_TREE_DEPTH} (use --max-depth)")
        left, right = tree.children_left, tree.children_right
        is_leaf = left == -1
        nodes = np.zeros(n, dtype=NODE_DTYPE)
        leaf_rows = np.cumsum(is_leaf) - 1
        nodes["feature"] = np.where(is_leaf, LEAF_FEATURE, tree.feature)
        nodes["threshold"] = [0.0 if is_leaf[i] else largest_float32_not_above(tree.threshold[i]) for i in range(n)]
        nodes["left"] = np.where(is_leaf, leaf_rows, left)
        nodes["right"] = np.where(is_leaf, 0, right)
        if np.any(~is_leaf & ((left <= np.arange(n)) | (right <= np.arange(n)))):
            raise ValueError(f"tree {t}: a child before its parent (sklearn's order changed?)")
        value = tree.value[is_leaf, 0, :]  # weighted class counts of the leaves
        value = value / value.sum(axis=1, keepdims=True)  # as DecisionTreeClassifier.predict_proba
        payload += struct.pack("<II", n, int(is_leaf.sum()))
        payload += nodes.tobytes()
        payload += value.astype("<f4").tobytes()
    header = b"FTRF" + struct.pack("<III", FORMAT_VERSION, len(payload), zlib.crc32(payload) & 0xFFFFFFFF)
    return header + bytes(payload)


def make_forest(trees, args):
    from sklearn.ensemble import RandomForestClassifier
    return RandomForestClassifier(n_estimators=trees, max_depth=args.max_depth, max_features=args.max_features,
                                  min_samples_leaf=args.min_samples_leaf, random_state=args.seed, n_jobs=args.jobs)


def per_row_seconds(clf, X, rows):
    """sklearn's predict_proba called on one row at a time (as the robot classifies each
    object when it is seen), mean seconds per row over the first `rows` rows."""
    rows = min(rows, len(X))
    start = time.perf_counter()
    for i in range(rows):
        clf.predict_proba(X[i:i + 1])
    return (time.perf_counter() - start) / max(rows, 1)


def cross_validate(names, X, y, groups, args):
    from sklearn.metrics import precision_recall_fscore_support
    from sklearn.model_selection import GroupKFold, StratifiedKFold, cross_val_predict
    if args.group_by:
        g = np.array(groups[args.group_by])
        if len(set(g)) < args.folds:
            raise InputError(f"--group-by {args.group_by}: {len(set(g))} groups, fewer than --folds {args.folds}")
        cv, cv_groups = GroupKFold(n_splits=args.folds), g
        how = f"{args.folds}-fold by {args.group_by}"
    else:
        cv, cv_groups = StratifiedKFold(n_splits=args.folds, shuffle=True, random_state=args.seed), None
        how = f"{args.folds}-fold stratified, shuffled with seed {args.seed}"
    labels = sorted(set(y.tolist()))
    results = []
    for trees in args.trees:
        start = time.perf_counter()
        pred = cross_val_predict(make_forest(trees, args), X, y, cv=cv, groups=cv_groups)
        seconds = time.perf_counter() - start
        p, r, _, support = precision_recall_fscore_support(y, pred, labels=labels, zero_division=0)
        results.append({"trees": trees, "accuracy": float(np.mean(pred == y)), "seconds": seconds,
                        "classes": [(CLASSES[c], int(s), float(rc), float(pc)) for c, s, rc, pc in zip(labels, support, r, p)]})
    return how, results


def print_results(how, results, out):
    print(f"cross-validation ({how}):", file=out)
    for res in results:
        print(f"  {res['trees']:4d} trees: accuracy {100 * res['accuracy']:6.2f} %  ({res['seconds']:.1f} s)", file=out)
    print(f"  {'class':8s} {'rows':>6s} " + " ".join(f"{str(r['trees']) + ' trees recall/precision %':>30s}" for r in results),
          file=out)
    for i, (name, support, _, _) in enumerate(results[0]["classes"]):
        cells = " ".join(f"{100 * r['classes'][i][2]:21.2f} / {100 * r['classes'][i][3]:6.2f}" for r in results)
        print(f"  {name:8s} {support:6d} {cells}", file=out)


def write_report(path, how, results):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["trees", "class", "rows", "recall", "precision", "accuracy", "cv"])
        for res in results:
            total = sum(c[1] for c in res["classes"])
            w.writerow([res["trees"], "all", total, "", "", f"{res['accuracy']:.6f}", how])
            for name, support, rc, pc in res["classes"]:
                w.writerow([res["trees"], name, support, f"{rc:.6f}", f"{pc:.6f}", "", how])


def write_probabilities(path, clf, X, y):
    proba = clf.predict_proba(X)
    with open(path, "w") as f:
        f.write("row,class,predicted," + ",".join("p_" + CLASSES[int(c)] for c in clf.classes_) + "\n")
        for i in range(len(X)):
            pred = CLASSES[int(clf.classes_[int(np.argmax(proba[i]))])]
            f.write(f"{i},{CLASSES[int(y[i])]},{pred}," + ",".join(f"{p:.9g}" for p in proba[i]) + "\n")


def positive_list(s):
    try:
        v = [int(x) for x in s.split(",") if x.strip()]
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{s}' is not a comma-separated list of tree counts")
    if not v or any(t < 1 or t > MAX_TREES for t in v):
        raise argparse.ArgumentTypeError(f"tree counts must be 1..{MAX_TREES}")
    return v


def parse_args(argv):
    p = argparse.ArgumentParser(
        prog="footing_train_objects.py",
        description="Trains the object classifier's random forest (sklearn) on object feature CSVs, reports "
                    "cross-validated accuracy and per-class recall/precision per tree count, and writes the "
                    "object forest file (docs/file-formats.md, \"Object forest file\").",
        epilog="CSV: '#' lines skipped; header with a 'class' column (unknown, post, trunk, bush, bench, wall, "
               "rock), the --ignore columns (row labels; --group-by may name one), every other column a "
               "finite-number feature. Exit status: 0 done, 1 bad input, 2 bad usage.")
    p.add_argument("--features-csv", nargs="+", required=True, metavar="FILE.csv", help="training tables")
    p.add_argument("--out", metavar="MODEL.ftrf", help="the forest file to write (--model-trees trees, every row)")
    p.add_argument("--trees", type=positive_list, default=[10, 100, 200], metavar="N,...",
                   help="tree counts to cross-validate (default: 10,100,200, the paper's)")
    p.add_argument("--model-trees", type=int, default=100, metavar="N", help="trees of the written forest (default: 100)")
    p.add_argument("--folds", type=int, default=10, metavar="K", help="cross-validation folds; < 2: none (default: 10)")
    p.add_argument("--group-by", metavar="COLUMN", help="cross-validate by whole groups of this --ignore column")
    p.add_argument("--ignore", default=DEFAULT_IGNORE, metavar="COL,...",
                   help=f"columns that are not features (default: {DEFAULT_IGNORE})")
    p.add_argument("--features", metavar="COL,...", help="use only these feature columns, in this order")
    p.add_argument("--seed", type=int, default=1, metavar="N", help="random_state of the forests and folds (default: 1)")
    p.add_argument("--max-depth", type=int, default=None, metavar="D", help="sklearn's max_depth (default: none; the file holds 64)")
    p.add_argument("--max-features", default="sqrt", metavar="F", help="sklearn's max_features (default: sqrt)")
    p.add_argument("--min-samples-leaf", type=int, default=1, metavar="N", help="sklearn's min_samples_leaf (default: 1)")
    p.add_argument("--jobs", type=int, default=1, metavar="N", help="sklearn's n_jobs (the result does not depend on it)")
    p.add_argument("--report", metavar="OUT.csv", help="write the cross-validation table: trees,class,rows,recall,precision,accuracy,cv")
    p.add_argument("--predict", metavar="FILE.csv", help="classify this table with the written forest (sklearn's predict_proba)")
    p.add_argument("--probabilities", metavar="OUT.csv", help="with --predict: row,class,predicted,p_<class>... per row")
    p.add_argument("--time-rows", type=int, default=0, metavar="N",
                   help="time sklearn's predict_proba one row at a time on N rows, per --trees count")
    a = p.parse_args(argv)
    if a.max_features not in ("sqrt", "log2"):
        try:
            a.max_features = float(a.max_features) if "." in a.max_features else int(a.max_features)
        except ValueError:
            p.error(f"--max-features: '{a.max_features}' is not sqrt, log2 or a number")
    if a.model_trees < 1 or a.model_trees > MAX_TREES:
        p.error(f"--model-trees must be 1..{MAX_TREES}")
    if a.probabilities and not (a.predict and a.out):
        p.error("--probabilities needs --predict and --out")
    a.ignore = set(x for x in a.ignore.split(",") if x)
    a.features = [x for x in a.features.split(",") if x] if a.features else None
    if a.group_by and a.group_by not in a.ignore:
        p.error(f"--group-by {a.group_by}: not one of the --ignore columns")
    return a


def main(argv):
    args = parse_args(argv)
    try:
        names, X, y, groups = read_tables(args.features_csv, args.ignore, args.features)
        if len(names) > MAX_FEATURES:
            raise InputError(f"{len(names)} feature columns, the file holds at most {MAX_FEATURES}")
        counts = {CLASSES[c]: int(np.sum(y == c)) for c in sorted(set(y.tolist()))}
        if len(counts) < 2:
            raise InputError(f"{args.features_csv[0]}: rows of {len(counts)} class(es); a classifier needs 2 or more")
        import sklearn
        print(f"{len(y)} rows, {len(names)} features ({','.join(names)}); " +
              ", ".join(f"{c} {n}" for c, n in counts.items()) + f"; sklearn {sklearn.__version__}")
        results = []
        if args.folds >= 2:
            if args.group_by is None and min(counts.values()) < args.folds:
                raise InputError(f"a class has fewer rows than --folds {args.folds}: {counts}")
            how, results = cross_validate(names, X, y, groups, args)
            print_results(how, results, sys.stdout)
            if args.report:
                write_report(args.report, how, results)
                print(f"wrote {args.report}")
        if args.time_rows > 0:
            print(f"sklearn predict_proba, one row per call, {min(args.time_rows, len(X))} rows:")
            for trees in args.trees:
                clf = make_forest(trees, args).fit(X, y)
                print(f"  {trees:4d} trees: {1e6 * per_row_seconds(clf, X, args.time_rows):9.1f} us per object")
        if args.out:
            clf = make_forest(args.model_trees, args).fit(X, y)
            cv = next((r["accuracy"] for r in results if r["trees"] == args.model_trees), float("nan"))
            note = f"sklearn {sklearn.__version__} RandomForestClassifier; trained on " + " ".join(args.features_csv)
            data = forest_bytes(clf, names, len(y), args.seed, cv, note)
            with open(args.out, "wb") as f:
                f.write(data)
            nodes = sum(e.tree_.node_count for e in clf.estimators_)
            depth = max(e.tree_.max_depth for e in clf.estimators_)
            print(f"wrote {args.out} ({len(data)} bytes): {args.model_trees} trees, {nodes} nodes, depth {depth}")
            if args.predict:
                pn, pX, py, _ = read_table(args.predict, args.ignore, names)
                if args.probabilities:
                    write_probabilities(args.probabilities, clf, pX, py)
                    print(f"wrote {args.probabilities}")
                acc = float(np.mean(clf.predict(pX) == py))
                print(f"{args.predict}: {len(py)} rows, accuracy {100 * acc:.2f} %")
    except InputError as e:
        print(f"footing_train_objects.py: {e}", file=sys.stderr)
        return 1
    except (OSError, ValueError) as e:
        print(f"footing_train_objects.py: error: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
