#!/usr/bin/env python3
"""footing-train-obstacles and footing-bench --obstacle-model, run for real: a model trained
from a small feature file is written and scored; a malformed feature file is refused naming
FILE:LINE and the field; a model file with one corrupted byte is refused by footing-bench
naming the file (docs/file-formats.md, "Obstacle model file").

usage: obstacle_model_cli_test.py TRAINER [BENCH]
"""
import os
import random
import subprocess
import sys
import tempfile


def features_csv(path, rows_per_class=60, seed=5):
    rnd = random.Random(seed)
    with open(path, "w") as f:
        f.write("# footing obstacle features, version 1\n")
        f.write("scenario,sweep,point,kind,object,height_m," + ",".join(f"f{i}" for i in range(1, 24)) + "\n")
        for i in range(2 * rows_per_class):
            hard = i % 2 == 1
            v = ["0"] * 23
            v[9] = f"{(0.02 if hard else 0.005) + rnd.gauss(0, 0.002):.6g}"   # f10
            v[14] = f"{(0.6 if hard else 0.15) + rnd.gauss(0, 0.08):.6g}"     # f15
            v[0] = "nan"                                                      # f1: no colour
            f.write(f"synthetic,{i // 10},{i},{'hard' if hard else 'soft'},{1 if hard else 0},0.2000," + ",".join(v) + "\n")


def run(args):
    p = subprocess.run(args, capture_output=True, text=True, timeout=300)
    return p.returncode, p.stdout, p.stderr


def main():
    trainer = sys.argv[1]
    bench = sys.argv[2] if len(sys.argv) > 2 else None
    failures = []
    with tempfile.TemporaryDirectory() as d:
        csv = os.path.join(d, "features.csv")
        features_csv(csv)
        model = os.path.join(d, "model.fobs")
        rc, out, err = run([trainer, "--features", csv, "--out", model, "--features-used", "f1,f10,f15",
                            "--per-class", "0", "--folds", "3", "--test", csv])
        if rc != 0:
            failures.append(f"training exited {rc}: {err}")
        for want in ("cv accuracy", "wrote " + model, "held out", "missing values"):
            if want not in out:
                failures.append(f"training output lacks '{want}':\n{out}")
        if "accuracy 100.00 %" not in out:
            failures.append(f"separable rows not all right on the training file:\n{out}")
        data = open(model, "rb").read() if os.path.exists(model) else b""
        if data[:4] != b"FTOB":
            failures.append("model file does not start with FTOB")

        bad_csv = os.path.join(d, "bad.csv")
        with open(csv) as f:
            lines = f.readlines()
        lines[5] = lines[5].replace("synthetic,", "synthetic,x", 1)  # sweep 'x0': not a number
        with open(bad_csv, "w") as f:
            f.writelines(lines)
        rc, out, err = run([trainer, "--features", bad_csv, "--out", os.path.join(d, "m2.fobs")])
        if rc != 1 or f"{bad_csv}: 6: field 'sweep'" not in err:
            failures.append(f"malformed file: exit {rc}, stderr: {err}")

        if bench and data:
            corrupt = os.path.join(d, "corrupt.fobs")
            b = bytearray(data)
            b[40] ^= 0x01
            open(corrupt, "wb").write(bytes(b))
            report = os.path.join(d, "report")
            os.mkdir(report)
            rc, out, err = run([bench, "--scenario", "park_edge", "--segmenter", "laser", "--classifier", "simple",
                                "--duration", "1", "--report", report, "--obstacle-model", corrupt, "--no-figures"])
            if rc != 1 or f"{corrupt}: crc mismatch" not in err:
                failures.append(f"corrupted model: exit {rc}, stderr: {err}")
    for f in failures:
        print("FAIL:", f)
    print("ok" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
