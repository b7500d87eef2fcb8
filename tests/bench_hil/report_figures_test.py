#!/usr/bin/python3
"""ctest bench_report_figures: bench/hil/tools/report_figures.py on the small report in
tests/bench_hil/figures/ (CSV fixtures; the camera PNG and the bird's-eye PGMs are made
here). Checks that every figure is written at its size, that the terrain palette's
colours (read from terrain_palette.hpp, not copied) are in the legends, that bad input
names its file and line, and that a Python without matplotlib gets exit status 3 and a
message naming the package.

usage: report_figures_test.py SOURCE_DIR WORK_DIR
Needs /usr/bin/python3 with python3-matplotlib (scripts/setup installs it): without it
the test fails, saying so.
"""

import os
import re
import shutil
import struct
import subprocess
import sys

FAILURES = []


def check(cond, what):
    print(("ok   " if cond else "FAIL ") + what)
    if not cond:
        FAILURES.append(what)


def png_size(path):
    with open(path, "rb") as f:
        head = f.read(24)
    if head[:8] != b"\x89PNG\r\n\x1a\n" or head[12:16] != b"IHDR":
        return None
    return struct.unpack(">II", head[16:24])


def palette(source):
    text = open(os.path.join(source, "perception/core/include/footing/core/terrain_palette.hpp")).read()
    return {n: (int(r), int(g), int(b))
            for r, g, b, n in re.findall(r"\{\s*(\d+),\s*(\d+),\s*(\d+)\},\s*//\s*(\w+)", text)}


def colours_in(path):
    import matplotlib.image as mpimg
    import numpy as np
    a = mpimg.imread(path)
    a = np.round(a[..., :3] * 255).astype(int) if a.dtype != np.uint8 else a[..., :3].astype(int)
    return {tuple(c) for c in np.unique(a.reshape(-1, 3), axis=0)}


def make_inputs(work):
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    # A 64 x 48 grey-blue "camera image".
    img = np.zeros((48, 64, 3), dtype=np.uint8)
    img[:, :] = (90, 100, 110)
    img[24:, :] = (120, 120, 120)
    plt.imsave(os.path.join(work, "camera_tiny.png"), img)
    # 40 x 30 bird's-eye layers: the truth in stripes of every class, the map half unknown.
    truth = np.zeros((30, 40), dtype=">u2")
    for x in range(40):
        truth[:, x] = 1 + x // 10
    labels = truth.copy()
    labels[:15, :] = 0
    labels[20:, 30:] = 2  # wrong: sand on metal
    for name, a in (("birdseye_tiny_map.pgm", labels), ("birdseye_tiny_truth.pgm", truth)):
        with open(os.path.join(work, name), "wb") as f:
            f.write(b"P5\n40 30\n65535\n" + a.tobytes())
    # The map's mosaic: 2 m x 0.6 m at 4 cm, a class per 0.5 m, a step at x = 1 (rough), a
    # gap at the end, a strip of unknown negotiability.
    with open(os.path.join(work, "maplayers_tiny.csv"), "w") as f:
        f.write("x_m,y_m,elevation_m,truth_height_m,terrain,truth_terrain,negotiability,truth_negotiability\n")
        for j in range(15):
            for i in range(50):
                x, y = 0.02 + 0.04 * i, -0.3 + 0.02 + 0.04 * j
                c = 1 + i // 13
                h = 0.12 if x > 1.0 else 0.0
                n = 2 if abs(x - 1.0) < 0.06 else (4 if i >= 46 else (0 if j == 0 else 1))
                f.write(f"{x:.3f},{y:.3f},{h + 0.003:.4f},{h:.4f},{c},{c},{n},{n if n else 1}\n")


def run(script, args, env=None):
    p = subprocess.run(["/usr/bin/python3", script] + args, capture_output=True, text=True, env=env)
    return p.returncode, p.stdout + p.stderr


def main():
    if len(sys.argv) != 3:
        print(__doc__)
        return 2
    source, work = sys.argv[1], sys.argv[2]
    try:
        import matplotlib  # noqa: F401
        import numpy  # noqa: F401
    except ImportError as e:
        print(f"FAIL python3-matplotlib (or numpy) is missing for {sys.executable}: {e}; run scripts/setup")
        return 1
    script = os.path.join(source, "bench/hil/tools/report_figures.py")
    report = os.path.join(work, "report")
    shutil.rmtree(work, ignore_errors=True)
    shutil.copytree(os.path.join(source, "tests/bench_hil/figures"), report)
    make_inputs(report)

    rc, out = run(script, [report])
    print(out, end="")
    check(rc == 0, f"report_figures.py REPORT_DIR exits 0 (got {rc})")
    expected = {  # figure size in inches x 100 dpi, as the script sets it
        "chart.png": (800, 550),          # 2 scenarios x 4 segmenters: 0.65 * 8 + 2.5 < 8 inches wide
        "chart_classes.png": (820, 420),  # 2 scenarios: 2.6 * 2 + 3 inches wide
        "birdseye_tiny.png": (1300, 580),
        "overlay_tiny.png": (900, 460),   # a 64 x 48 camera image: the smallest panels
        "curves_tiny.png": (960, 600),
    }
    for name, size in expected.items():
        path = os.path.join(report, name)
        got = png_size(path) if os.path.exists(path) else None
        check(got == size, f"{name} is a PNG of {size[0]} x {size[1]} (got {got})")

    pal = palette(source)
    check(len(pal) == 5, "terrain_palette.hpp has its five classes")
    materials = ["grass", "sand", "concrete", "metal"]
    for name in ("birdseye_tiny.png", "overlay_tiny.png", "chart_classes.png"):
        path = os.path.join(report, name)
        if not os.path.exists(path):
            continue
        present = colours_in(path)
        for m in materials:
            check(pal[m] in present, f"{name} shows {m} in the palette's colour {pal[m]}")
    if os.path.exists(os.path.join(report, "birdseye_tiny.png")):
        check((60, 60, 60) in colours_in(os.path.join(report, "birdseye_tiny.png")),
              "birdseye_tiny.png shows unknown cells grey (60, 60, 60)")
    for layer in ("elevation", "terrain", "negotiability"):
        path = os.path.join(report, f"maplayers_tiny_{layer}.png")
        got = png_size(path) if os.path.exists(path) else None
        check(got is not None and got[0] >= 400 and got[1] >= 300, f"maplayers_tiny_{layer}.png written (got {got})")
    if os.path.exists(os.path.join(report, "maplayers_tiny_terrain.png")):
        present = colours_in(os.path.join(report, "maplayers_tiny_terrain.png"))
        for m in materials:
            check(pal[m] in present, f"maplayers_tiny_terrain.png shows {m} in the palette's colour {pal[m]}")
    if os.path.exists(os.path.join(report, "maplayers_tiny_negotiability.png")):
        present = colours_in(os.path.join(report, "maplayers_tiny_negotiability.png"))
        for n, c in (("free", (120, 200, 120)), ("rough", (240, 170, 40)), ("gap", (120, 40, 160)),
                     ("unknown", (60, 60, 60))):
            check(c in present, f"maplayers_tiny_negotiability.png shows {n} in {c}")
    if os.path.exists(os.path.join(report, "curves_tiny.png")):
        present = colours_in(os.path.join(report, "curves_tiny.png"))
        check(pal["grass"] in present and pal["concrete"] in present,
              "curves_tiny.png draws grass and asphalt (concrete) in their classes' colours")
    if os.path.exists(os.path.join(report, "chart.png")):
        present = colours_in(os.path.join(report, "chart.png"))
        check((70, 130, 200) in present and (40, 170, 90) in present,
              "chart.png has the classifier colours table.md names (blue, green)")

    # --curves: footing-train's summary alone.
    out_png = os.path.join(work, "fig2.png")
    rc, out = run(script, ["--curves", os.path.join(report, "curves_tiny.csv"), "--out", out_png])
    check(rc == 0 and png_size(out_png) == (960, 600), f"--curves writes a 960 x 600 figure (rc {rc}): {out.strip()}")

    # Bad input names the file and line.
    bad = os.path.join(work, "bad")
    os.makedirs(bad)
    with open(os.path.join(bad, "metrics.csv"), "w") as f:
        f.write("scenario,segmenter,classifier,accuracy\nx,laser,simple,0.5\nx,cloud,simple,abc\n")
    rc, out = run(script, [bad])
    check(rc == 1 and "metrics.csv:3: accuracy: not a number" in out, f"a bad number: exit 1, file:line ({out.strip()})")
    with open(os.path.join(bad, "metrics.csv"), "w") as f:
        f.write("scenario,segmenter\nx,laser\n")
    rc, out = run(script, [bad])
    check(rc == 1 and "metrics.csv:1: missing column(s) classifier, accuracy" in out,
          f"a missing column: exit 1, named ({out.strip()})")
    os.remove(os.path.join(bad, "metrics.csv"))
    with open(os.path.join(bad, "maplayers_x.csv"), "w") as f:
        f.write("x_m,y_m,elevation_m,truth_height_m,terrain,truth_terrain,negotiability,truth_negotiability\n"
                "0.02,0.02,0,0,1,1,1,1\n0.06,0.02,0,0,1,1,7,1\n")
    rc, out = run(script, [bad])
    check(rc == 1 and "maplayers_x.csv:3: negotiability: 7 is not 0..4" in out,
          f"a bad negotiability value: exit 1, file:line ({out.strip()})")
    rc, out = run(script, [])
    check(rc == 2, f"no arguments: usage error, exit 2 (got {rc})")

    # A Python without matplotlib: exit 3, naming the Debian package.
    fake = os.path.join(work, "no-matplotlib", "matplotlib")
    os.makedirs(fake)
    with open(os.path.join(fake, "__init__.py"), "w") as f:
        f.write("raise ImportError('hidden by report_figures_test.py')\n")
    env = dict(os.environ, PYTHONPATH=os.path.dirname(fake))
    rc, out = run(script, [report], env=env)
    check(rc == 3 and "python3-matplotlib" in out, f"without matplotlib: exit 3 naming python3-matplotlib ({out.strip()})")

    if FAILURES:
        print(f"{len(FAILURES)} check(s) failed")
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
