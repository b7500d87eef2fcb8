#!/usr/bin/python3
"""The likelihood's segment rule replayed on recorded segments: per-class precision and
recall of Color + likelihood for other per-point caps and contamination fractions.

  segment_rules.py REPORT_DIR [SCENARIO ...] [--cap 12,6,...] [--eps 0,0.01,...]
                   [--fit 0.05,0.1,...] [--iterations N]
                   [--margin NATS] [--min-points N] [--prior G,S,C,M]

Reads footing-bench --segments' segments_<s>.csv and segment_points_<s>.csv
(docs/file-formats.md, "Bench segment records"): each segment's points' per-class log
densities as the bench's classifier computed them. For each (cap, eps) a segment's
score per class k is

    sum_i  max( ln((1 - eps) p_k(x_i) + eps q(x_i)),  best_i - cap )   + ln prior_k

with q(x) the mean of the classes' densities at the reading (a point of the segment
that belongs to another material: the contamination model of docs/intensity-model.md)
and best_i the point's highest term; eps = 0 and cap = 12 is the classifier as it was.
With --fit, the classifier's fitted rule instead (docs/intensity-model.md, "Mixed
segments"): per class k the share e_k of the segment's readings that are another class's,
and the weights of those classes, fitted by --iterations EM steps under a Beta(1, 1/c - 1)
prior of mean c (e_k <= 1/2), then the score as above at the fit plus the prior's log
density, (1/c - 2) ln(1 - e_k). One rule per (cap, c); needs numpy.
Segments below --min-points points, or whose margin is below --margin nats, are unknown.
Every point of a segment takes its label, scored against its truth as the bench does.
Prints one line per rule and scenario: accuracy, and precision/recall per class.
"""
import argparse
import csv
import glob
import math
import os
import sys

CLASSES = ["grass", "sand", "concrete", "metal"]


def read_segments(path):
    with open(path, newline="", encoding="utf-8") as f:
        rows = []
        reader = csv.DictReader(f)
        for row in reader:
            try:
                rows.append((int(row["points"]), [int(row[f"truth_{c}"]) for c in CLASSES]))
            except (KeyError, TypeError, ValueError):
                sys.exit(f"{path}:{reader.line_num}: a missing column or not a number")
    return rows


def read_points(path, n_records):
    per = [[] for _ in range(n_records)]
    with open(path, newline="", encoding="utf-8") as f:
        reader = csv.DictReader(f)
        for row in reader:
            try:
                rec = int(row["record"])
                lp = [float(row[f"log_density_{c}"]) if row[f"log_density_{c}"] else -math.inf for c in CLASSES]
            except (KeyError, TypeError, ValueError):
                sys.exit(f"{path}:{reader.line_num}: not a number")
            if not 0 <= rec < n_records:
                sys.exit(f"{path}:{reader.line_num}: record {rec} not in the segments file")
            per[rec].append(lp)
    return per


def label(points, cap, eps, margin, prior):
    sums = list(prior)
    have = [False] * len(CLASSES)
    for lp in points:
        top = max(lp)
        rel = [math.exp(v - top) if v > -math.inf else 0.0 for v in lp]
        valid = [v > -math.inf for v in lp]
        nvalid = sum(valid)
        q = sum(rel) / nvalid
        terms = []
        for k in range(len(CLASSES)):
            if eps > 0.0:
                t = top + math.log((1.0 - eps) * rel[k] + eps * q)
            else:
                t = lp[k]
            terms.append(t)
        best = max(terms)
        for k in range(len(CLASSES)):
            sums[k] += max(terms[k], best - cap)
            have[k] = have[k] or valid[k]
    order = sorted((s, k) for k, s in enumerate(sums) if have[k])
    if not order:
        return None
    if len(order) > 1 and order[-1][0] - order[-2][0] < margin:
        return None
    return order[-1][1]


def label_fit(points, cap, c, iterations, margin, prior):
    """The fitted rule, as Classifier::likelihood_segment computes it."""
    import numpy as np
    lp = np.array(points, dtype=float)
    top = lp.max(axis=1, keepdims=True)
    rel = np.where(np.isfinite(lp), np.exp(np.maximum(lp - top, -700.0)), 0.0)
    cand = (rel > 0.0).any(axis=0)
    n, kk = rel.shape
    b = 1.0 / c - 1.0
    e = np.zeros(kk)
    w = np.zeros((kk, kk))
    for m in range(kk):
        others = [k for k in range(kk) if k != m and cand[k]]
        if cand[m] and others:
            e[m] = c
            w[m, others] = 1.0 / len(others)
    for _ in range(iterations):
        for m in range(kk):
            if not cand[m] or e[m] <= 0.0:
                continue
            q = rel @ w[m]
            den = (1.0 - e[m]) * rel[:, m] + e[m] * q
            ok = den > 0.0
            f = np.where(ok, e[m] / np.where(ok, den, 1.0), 0.0)
            se = float(np.sum(f * q))
            sw = (f[:, None] * rel * w[m]).sum(axis=0)
            e[m] = min(0.5, se / (n + b - 1.0))
            if sw.sum() > 0.0:
                w[m] = sw / sw.sum()
    terms = np.full((n, kk), -np.inf)
    for m in range(kk):
        if cand[m]:
            mix = (1.0 - e[m]) * rel[:, m] + e[m] * (rel @ w[m])
            with np.errstate(divide="ignore"):
                terms[:, m] = np.log(mix)
    floor = terms.max(axis=1, keepdims=True) - cap
    sums = np.maximum(terms, floor).sum(axis=0)
    order = []
    for m in range(kk):
        if cand[m]:
            pe = (b - 1.0) * math.log1p(-e[m]) if e[m] > 0.0 else 0.0
            order.append((float(sums[m]) + pe + prior[m], m))
    order.sort()
    if not order:
        return None
    if len(order) > 1 and order[-1][0] - order[-2][0] < margin:
        return None
    return order[-1][1]


def score(segments, points, cap, eps, margin, min_points, prior, fit=None, iterations=3):
    tp = [0] * 4
    fp = [0] * 4
    fn = [0] * 4
    total = correct = 0
    for (n, truth), pts in zip(segments, points):
        if n < min_points or not pts:
            lab = None
        elif fit is not None:
            lab = label_fit(pts, cap, fit, iterations, margin, prior)
        else:
            lab = label(pts, cap, eps, margin, prior)
        for t, c in enumerate(truth):
            total += c
            if lab == t:
                tp[t] += c
                correct += c
            else:
                fn[t] += c
                if lab is not None:
                    fp[lab] += c
    return total, correct, tp, fp, fn


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0],
                                 epilog="Exit status: 0 done, 1 a missing or malformed file (named), 2 usage.")
    ap.add_argument("report")
    ap.add_argument("scenario", nargs="*")
    ap.add_argument("--cap", default="12", help="comma-separated per-point caps in nats (default 12)")
    ap.add_argument("--eps", default="0", help="comma-separated contamination fractions (default 0)")
    ap.add_argument("--fit", default="", help="comma-separated prior mean shares c of the fitted rule (replaces --eps)")
    ap.add_argument("--iterations", type=int, default=3, help="EM steps of the fitted rule (default 3)")
    ap.add_argument("--margin", type=float, default=2.0, help="abstention margin in nats (default 2)")
    ap.add_argument("--min-points", type=int, default=10)
    ap.add_argument("--prior", default="0,0,0,0",
                    help="log prior in nats of grass,sand,concrete,metal (default 0,0,0,0: uniform)")
    a = ap.parse_args()
    names = a.scenario or sorted(os.path.basename(p)[len("segments_"):-4]
                                 for p in glob.glob(os.path.join(a.report, "segments_*.csv")))
    prior = [float(v) for v in a.prior.split(",")]
    if len(prior) != len(CLASSES):
        sys.exit(f"--prior: {len(CLASSES)} values expected (grass,sand,concrete,metal)")
    if not names:
        sys.exit(f"{a.report}: no segments_<s>.csv (run footing-bench with --segments)")
    data = {}
    for s in names:
        for f in (f"segments_{s}.csv", f"segment_points_{s}.csv"):
            if not os.path.exists(os.path.join(a.report, f)):
                sys.exit(f"{os.path.join(a.report, f)}: no such file")
        seg = read_segments(os.path.join(a.report, f"segments_{s}.csv"))
        data[s] = (seg, read_points(os.path.join(a.report, f"segment_points_{s}.csv"), len(seg)))
    rules = ([("fit", float(v)) for v in a.fit.split(",")] if a.fit else
             [("eps", float(v)) for v in a.eps.split(",")])
    if any(kind == "fit" and not 0.0 < v <= 0.5 for kind, v in rules):
        sys.exit("--fit: prior mean shares must be in (0, 0.5]")
    for cap in [float(v) for v in a.cap.split(",")]:
        for kind, v in rules:
            worst = 1.0
            for s in names:
                total, correct, tp, fp, fn = score(*data[s], cap, v if kind == "eps" else 0.0, a.margin,
                                                   a.min_points, prior, v if kind == "fit" else None, a.iterations)
                cells = []
                for k, c in enumerate(CLASSES):
                    if tp[k] + fp[k] + fn[k] == 0:
                        cells.append(f"{c} -")
                        continue
                    p = tp[k] / (tp[k] + fp[k]) if tp[k] + fp[k] else 0.0
                    r = tp[k] / (tp[k] + fn[k]) if tp[k] + fn[k] else 0.0
                    worst = min(worst, p, r) if tp[k] + fn[k] > 0 else worst
                    cells.append(f"{c} {p:.2f}/{r:.2f}")
                print(f"cap {cap:5.1f} {kind} {v:5.3f} {s:10} acc {100.0 * correct / max(total, 1):5.1f} %  " +
                      "  ".join(cells))
            print(f"cap {cap:5.1f} {kind} {v:5.3f} lowest precision or recall of a class in the truth: {worst:.2f}")

if __name__ == "__main__":
    main()
