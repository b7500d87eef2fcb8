#!/usr/bin/env python3
"""footing_train_objects.py and footing-object-forest, run for real: a forest trained by
sklearn on a seeded synthetic table is written; footing's RandomForest (through
footing-object-forest, reading the table with its columns in another order) gives sklearn's
predict_proba to 1e-6 and the same classes; the same rows and seed give the same bytes; bad
CSV rows are refused naming FILE: LINE and the field; a corrupted or cut model file is
refused naming the file (docs/file-formats.md, "Object forest file").

usage: object_forest_cli_test.py TRAINER.py TOOL
"""
import csv
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import synthetic_objects  # noqa: E402

PYTHON = "/usr/bin/python3"


def run(args):
    p = subprocess.run(args, capture_output=True, text=True, timeout=600)
    return p.returncode, p.stdout, p.stderr


def read_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def main():
    trainer, tool = sys.argv[1], sys.argv[2]
    failures = []
    with tempfile.TemporaryDirectory() as d:
        train, test = os.path.join(d, "train.csv"), os.path.join(d, "test.csv")
        synthetic_objects.write_table(train, 60, seed=11)
        synthetic_objects.write_table(test, 30, seed=12)
        model, sk, report = os.path.join(d, "m.ftrf"), os.path.join(d, "sk.csv"), os.path.join(d, "report.csv")
        train_args = [PYTHON, trainer, "--features-csv", train, "--trees", "10,30", "--model-trees", "30",
                      "--folds", "5", "--seed", "4"]
        rc, out, err = run(train_args + ["--out", model, "--predict", test, "--probabilities", sk, "--report", report])
        if rc != 0:
            failures.append(f"training exited {rc}: {err}")
        for want in ("cross-validation (5-fold", "30 trees: accuracy", "wrote " + model, "post "):
            if want not in out:
                failures.append(f"training output lacks '{want}':\n{out}")
        if os.path.exists(report):
            rows = read_rows(report)
            if {r["class"] for r in rows} != {"all", "post", "trunk", "bush", "bench", "wall", "rock"} or len(rows) != 14:
                failures.append(f"report has the wrong rows: {rows[:3]} ...")
        data = open(model, "rb").read() if os.path.exists(model) else b""
        if data[:4] != b"FTRF":
            failures.append("model file does not start with FTRF")

        # The C++ side reads the test table with its columns reversed: it finds them by name.
        shuffled = os.path.join(d, "shuffled.csv")
        with open(test) as f:
            lines = [ln for ln in f if not ln.startswith("#")]
        with open(shuffled, "w") as f:
            for ln in lines:
                f.write(",".join(reversed(ln.rstrip("\n").split(","))) + "\n")
        cpp = os.path.join(d, "cpp.csv")
        rc, out, err = run([tool, "--model", model, "--features", shuffled, "--probabilities", cpp, "--repeat", "2"])
        if rc != 0:
            failures.append(f"footing-object-forest exited {rc}: {err}")
        for want in ("30 trees", "accuracy", "recall %", "us per object"):
            if want not in out:
                failures.append(f"footing-object-forest output lacks '{want}':\n{out}")
        if os.path.exists(cpp) and os.path.exists(sk):
            a, b = read_rows(sk), read_rows(cpp)
            if len(a) != len(b) or len(a) != 180:
                failures.append(f"{len(a)} sklearn rows, {len(b)} footing rows (180 expected)")
            worst = 0.0
            for ra, rb in zip(a, b):
                ps = [k for k in ra if k.startswith("p_")]
                diff = max(abs(float(ra[k]) - float(rb[k])) for k in ps)
                worst = max(worst, diff)
                top = sorted((float(ra[k]) for k in ps), reverse=True)
                if ra["predicted"] != rb["predicted"] and top[0] - top[1] > 1e-6:
                    failures.append(f"row {ra['row']}: sklearn {ra['predicted']}, footing {rb['predicted']}")
            if worst > 1e-6:
                failures.append(f"probabilities differ from sklearn's by up to {worst:.3g}")
            print(f"compared {len(a)} rows: largest probability difference {worst:.3g}")

        # sklearn compares the float32 x with a float64 threshold: between training values
        # 1 and 1 + 3 ulp the threshold is 1 + 1.5 ulp, which no float32 is; 1 + 2 ulp is
        # above it (wall). A threshold rounded to the nearest float32 (1 + 2 ulp, even)
        # would send it left (post); the file's largest float32 not above sends it right.
        ulp = 2.0 ** -23
        edge_train, edge_test = os.path.join(d, "edge_train.csv"), os.path.join(d, "edge_test.csv")
        with open(edge_train, "w") as f:
            f.write("class,x\n" + "post,1\n" * 10 + f"wall,{1 + 3 * ulp:.9g}\n" * 10)
        with open(edge_test, "w") as f:
            f.write(f"class,x\npost,1\npost,{1 + ulp:.9g}\nwall,{1 + 2 * ulp:.9g}\nwall,{1 + 3 * ulp:.9g}\n")
        edge_model, edge_sk, edge_cpp = (os.path.join(d, n) for n in ("edge.ftrf", "edge_sk.csv", "edge_cpp.csv"))
        rc, out, err = run([PYTHON, trainer, "--features-csv", edge_train, "--folds", "0", "--model-trees", "3",
                            "--out", edge_model, "--predict", edge_test, "--probabilities", edge_sk])
        rc2, _, err2 = run([tool, "--model", edge_model, "--features", edge_test, "--probabilities", edge_cpp])
        if rc != 0 or rc2 != 0:
            failures.append(f"threshold edge: trainer exit {rc} ({err}), tool exit {rc2} ({err2})")
        else:
            want = ["post", "post", "wall", "wall"]
            got_sk = [r["predicted"] for r in read_rows(edge_sk)]
            got_cpp = [r["predicted"] for r in read_rows(edge_cpp)]
            if got_sk != want or got_cpp != want:
                failures.append(f"threshold edge: sklearn {got_sk}, footing {got_cpp}, expected {want}")

        # Same rows, same seed: the same file.
        again = os.path.join(d, "again.ftrf")
        rc, _, err = run(train_args + ["--out", again])
        if rc != 0 or not os.path.exists(again) or open(again, "rb").read() != data:
            failures.append(f"retraining with the same seed gave another file (exit {rc}, {err})")

        # Bad CSV rows, named by file, line and field.
        with open(train) as f:
            lines = f.readlines()
        bad = os.path.join(d, "bad.csv")
        bad_lines = list(lines)
        fields = bad_lines[4].split(",")
        fields[4] = "x1"  # width_m of the third data row (line 5)
        bad_lines[4] = ",".join(fields)
        open(bad, "w").writelines(bad_lines)
        rc, _, err = run([PYTHON, trainer, "--features-csv", bad, "--folds", "0"])
        if rc != 1 or f"{bad}: 5: field 'width_m': 'x1' is not a number" not in err:
            failures.append(f"trainer on a malformed number: exit {rc}, stderr: {err}")
        rc, _, err = run([tool, "--model", model, "--features", bad])
        if rc != 1 or f"{bad}: 5: field 'width_m': 'x1' is not a number" not in err:
            failures.append(f"tool on a malformed number: exit {rc}, stderr: {err}")
        bad_lines = list(lines)
        bad_lines[6] = bad_lines[6].replace(",post,", ",pillar,", 1)
        open(bad, "w").writelines(bad_lines)
        rc, _, err = run([PYTHON, trainer, "--features-csv", bad, "--folds", "0"])
        if rc != 1 or f"{bad}: 7: field 'class': 'pillar' is no object class" not in err:
            failures.append(f"trainer on an unknown class: exit {rc}, stderr: {err}")
        bad_lines = list(lines)
        bad_lines[8] = bad_lines[8].rstrip("\n") + ",1\n"
        open(bad, "w").writelines(bad_lines)
        rc, _, err = run([tool, "--model", model, "--features", bad])
        if rc != 1 or f"{bad}: 9: 12 fields, the header has 11" not in err:
            failures.append(f"tool on a long row: exit {rc}, stderr: {err}")
        bad_lines = [lines[0], lines[1].replace("planarity", "flatness")] + lines[2:]
        open(bad, "w").writelines(bad_lines)
        rc, _, err = run([tool, "--model", model, "--features", bad])
        if rc != 1 or "header has no column 'planarity', a feature of the model" not in err:
            failures.append(f"tool on a missing feature column: exit {rc}, stderr: {err}")

        # A corrupted byte, a cut file.
        if data:
            corrupt = os.path.join(d, "corrupt.ftrf")
            b = bytearray(data)
            b[len(b) // 2] ^= 0x04
            open(corrupt, "wb").write(bytes(b))
            rc, _, err = run([tool, "--model", corrupt, "--features", test])
            if rc != 1 or f"{corrupt}: crc mismatch" not in err:
                failures.append(f"corrupted model: exit {rc}, stderr: {err}")
            open(corrupt, "wb").write(data[:-5])
            rc, _, err = run([tool, "--model", corrupt, "--features", test])
            if rc != 1 or f"{corrupt}: header promises" not in err:
                failures.append(f"cut model: exit {rc}, stderr: {err}")

        for prog in ([PYTHON, trainer], [tool]):
            rc, out, _ = run(prog + ["--help"])
            if rc != 0 or "usage" not in out:
                failures.append(f"{prog[-1]} --help: exit {rc}")
    for f in failures:
        print("FAIL:", f)
    print("ok" if not failures else f"{len(failures)} failure(s)")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
