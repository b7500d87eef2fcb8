#!/usr/bin/python3
"""Draws the figures of a footing-bench report (and footing-train's Fig. 2 curves) with
matplotlib, from the data files the C++ side writes (formats: docs/bench.md, "The
report"; docs/file-formats.md).

  report_figures.py REPORT_DIR
      every figure whose data is in REPORT_DIR: chart.png and chart_classes.png from
      metrics.csv; birdseye_<s>.png from birdseye.csv and its PGM layers;
      overlay_<s>.png from camera_<s>.png and overlay_<s>.csv; curves_<s>.png from
      curves_<s>.csv; maplayers_<s>_{elevation,terrain,negotiability}.png from
      maplayers_<s>.csv (the terrain map's layers over the whole run, beside the truth). footing-bench --report runs this itself at the end.
  report_figures.py --curves SUMMARY.csv --out FILE.png [--title TEXT]
      the Fig. 2 curves of one footing-train --summary file.

Colours of terrain classes are read from the one palette,
perception/core/include/footing/core/terrain_palette.hpp (docs/architecture.md,
"Terrain colours"), so the figures cannot drift from the C++ pictures.

Headless (the Agg backend). Exit status: 0 done, 1 bad input or a write failed (the
message names the file and line), 2 usage error, 3 matplotlib is not installed (Debian's
python3-matplotlib; scripts/setup installs it).
"""

import argparse
import csv
import math
import os
import re
import sys

PROG = "report_figures.py"
HERE = os.path.dirname(os.path.abspath(__file__))
PALETTE_HEADER = os.path.join(HERE, "..", "..", "..", "perception", "core", "include", "footing", "core",
                              "terrain_palette.hpp")
CLASSES = ["unknown", "grass", "sand", "concrete", "metal"]  # TerrainClass values 0..4
MATERIALS = CLASSES[1:]
BIRDSEYE_UNKNOWN = (60, 60, 60)  # grey cells: the bird's-eye map's unknown (report.cpp)
# The classifier bars keep the colours table.md describes (grey, blue, orange, green).
CLASSIFIER_COLOURS = ["#787878", "#4682c8", "#e69628", "#28aa5a"]
DPI = 100


def size(width_in, height_in):
    """A figsize whose pixels are whole at DPI: matplotlib truncates width * dpi, and
    8.2 * 100 is 819.99... in binary, so a figure would lose its last column."""
    return (round(width_in * DPI) / DPI + 0.1 / DPI, round(height_in * DPI) / DPI + 0.1 / DPI)


class InputError(Exception):
    """A bad input file: the message names the file (and line)."""


def load_matplotlib():
    try:
        import matplotlib
    except ImportError:
        print(f"{PROG}: matplotlib is not installed for {sys.executable} "
              "(Debian package python3-matplotlib; scripts/setup installs it)", file=sys.stderr)
        sys.exit(3)
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    return plt


def read_palette(path=PALETTE_HEADER):
    """kTerrainPalette's five rows, in TerrainClass order: {name: (r, g, b)}."""
    try:
        with open(path, encoding="utf-8") as f:
            text = f.read()
    except OSError as e:
        raise InputError(f"{path}: cannot read the terrain palette: {e.strerror}") from e
    body = re.search(r"kTerrainPalette\s*=\s*\{\{(.*?)\}\};", text, re.S)
    rows = re.findall(r"\{\s*(\d+)\s*,\s*(\d+)\s*,\s*(\d+)\s*\}\s*,?\s*//\s*(\w+)", body.group(1) if body else "")
    palette = {name: (int(r), int(g), int(b)) for r, g, b, name in rows}
    if [n for *_, n in rows] != CLASSES:
        raise InputError(f"{path}: kTerrainPalette: expected rows {', '.join(CLASSES)} each with a '// name' comment")
    return palette


def rgb(c):
    return tuple(v / 255.0 for v in c)


def read_csv(path, required):
    """Rows as dicts; every column in `required` present. Errors name the file and line."""
    try:
        f = open(path, newline="", encoding="utf-8")
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}") from e
    with f:
        reader = csv.DictReader(f)
        missing = [c for c in required if c not in (reader.fieldnames or [])]
        if missing:
            raise InputError(f"{path}:1: missing column(s) {', '.join(missing)}")
        rows = []
        for row in reader:
            if None in row or any(row[c] is None for c in required):
                raise InputError(f"{path}:{reader.line_num}: wrong number of fields")
            row["_line"] = reader.line_num
            rows.append(row)
    return rows


def number(row, key, path):
    try:
        v = float(row[key])
    except ValueError:
        raise InputError(f"{path}:{row['_line']}: {key}: not a number: '{row[key]}'") from None
    if not math.isfinite(v):
        raise InputError(f"{path}:{row['_line']}: {key}: not finite: '{row[key]}'")
    return v


def read_pgm16(path):
    """A binary PGM (P5, maxval up to 65535) as a numpy array of rows."""
    import numpy as np
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        raise InputError(f"{path}: {e.strerror}") from e
    m = re.match(rb"P5\s+(\d+)\s+(\d+)\s+(\d+)\s", data)
    if not m:
        raise InputError(f"{path}: not a binary PGM (P5) header")
    w, h, maxval = (int(x) for x in m.groups())
    size = 2 if maxval > 255 else 1
    pixels = data[m.end():]
    if len(pixels) != w * h * size:
        raise InputError(f"{path}: {len(pixels)} bytes of pixels, the header declares {w}x{h}x{size}")
    return np.frombuffer(pixels, dtype=">u2" if size == 2 else "u1").reshape(h, w).astype(np.int64)


def class_legend(palette, names, unknown=None):
    import matplotlib.patches as mpatches
    handles = [mpatches.Patch(facecolor=rgb(palette[n]), edgecolor="black", linewidth=0.5, label=n)
               for n in names]
    if unknown is not None:
        handles.append(mpatches.Patch(facecolor=rgb(unknown[1]), edgecolor="black", linewidth=0.5,
                                      label=unknown[0]))
    return handles


def save(plt, fig, path, written):
    try:
        fig.savefig(path, dpi=DPI)
    except OSError as e:
        raise InputError(f"{path}: cannot write: {e.strerror}") from e
    plt.close(fig)
    written.append(os.path.basename(path))


# --- chart.png: accuracy of every segmenter x classifier per scenario ----------------------

def metrics_table(path):
    cols = ["scenario", "segmenter", "classifier", "accuracy"]
    rows = read_csv(path, cols)
    for r in rows:
        r["accuracy"] = number(r, "accuracy", path)
    return rows


def ordered(values):
    seen = []
    for v in values:
        if v not in seen:
            seen.append(v)
    return seen


def chart_accuracy(plt, rows, out, written):
    batch = [r for r in rows if not r["classifier"].startswith("streaming")]
    scenarios = ordered(r["scenario"] for r in batch)
    segmenters = ordered(r["segmenter"] for r in batch)
    classifiers = ordered(r["classifier"] for r in batch)
    acc = {(r["scenario"], r["segmenter"], r["classifier"]): r["accuracy"] for r in batch}
    bar_w = 0.8 / max(1, len(classifiers))
    group = len(segmenters) + 0.6  # a gap between scenario blocks
    fig, ax = plt.subplots(figsize=size(max(8.0, 0.65 * len(scenarios) * len(segmenters) + 2.5), 5.5))
    for ci, c in enumerate(classifiers):
        xs, ys = [], []
        for si, s in enumerate(scenarios):
            for gi, g in enumerate(segmenters):
                if (s, g, c) in acc:
                    xs.append(si * group + gi + (ci - (len(classifiers) - 1) / 2) * bar_w)
                    ys.append(100.0 * acc[(s, g, c)])
        ax.bar(xs, ys, width=bar_w, color=CLASSIFIER_COLOURS[ci % len(CLASSIFIER_COLOURS)], label=c,
               edgecolor="black", linewidth=0.3)
    ticks = [si * group + gi for si in range(len(scenarios)) for gi in range(len(segmenters))]
    ax.set_xticks(ticks, [g for _ in scenarios for g in segmenters], rotation=45, ha="right", fontsize=8)
    for si, s in enumerate(scenarios):
        ax.text(si * group + (len(segmenters) - 1) / 2, 101.5, s, ha="center", va="bottom", fontsize=9,
                fontweight="bold")
        if si > 0:
            ax.axvline(si * group - 0.8, color="black", linewidth=0.8)
    ax.set_ylim(0, 108)
    ax.set_yticks(range(0, 101, 10))
    ax.yaxis.grid(True, color="#e1e1e1")
    ax.set_axisbelow(True)
    ax.axhline(90, color="#c83c3c", linewidth=1.0, label="90 %")
    ax.set_xlim(-0.7, (len(scenarios) - 1) * group + len(segmenters) - 0.3)
    ax.set_ylabel("per-point accuracy (%)")
    ax.set_xlabel("segmenter, per scenario")
    ax.legend(title="classifier", loc="upper left", bbox_to_anchor=(1.0, 1.0), fontsize=8)
    fig.suptitle("Batch Algorithm 1 per tilt sweep: accuracy of every segmenter x classifier\n"
                 "(points labelled unknown count as wrong; table.md has the numbers)", fontsize=11)
    fig.tight_layout()
    save(plt, fig, out, written)


def chart_classes(plt, palette, path, out, written):
    """Per-class precision and recall of the on-board streaming pipeline, per scenario."""
    cols = [f"{k}_{m}" for m in MATERIALS for k in ("precision", "recall")]
    rows = [r for r in read_csv(path, ["scenario", "classifier"] + cols)
            if r["classifier"].startswith("streaming")]
    if not rows:
        return
    width_in = max(7.0, 2.6 * len(rows) + 3.0)
    fig, axes = plt.subplots(1, len(rows), figsize=size(width_in, 4.2), sharey=True, squeeze=False)
    for ax, r in zip(axes[0], rows):
        for mi, m in enumerate(MATERIALS):
            p, rc = number(r, f"precision_{m}", path), number(r, f"recall_{m}", path)
            colour = rgb(palette[m])
            ax.bar(mi - 0.2, 100 * p, 0.4, color=colour, edgecolor="black", linewidth=0.4)
            ax.bar(mi + 0.2, 100 * rc, 0.4, color=colour, edgecolor="black", linewidth=0.4, hatch="///")
        ax.set_xticks(range(len(MATERIALS)), MATERIALS, rotation=45, ha="right", fontsize=8)
        ax.set_title(r["scenario"], fontsize=9)
        ax.set_ylim(0, 100)
        ax.yaxis.grid(True, color="#e1e1e1")
        ax.set_axisbelow(True)
    axes[0][0].set_ylabel("%  (0 where the class is absent)")
    import matplotlib.patches as mpatches
    handles = [mpatches.Patch(facecolor="white", edgecolor="black", label="precision"),
               mpatches.Patch(facecolor="white", edgecolor="black", hatch="///", label="recall")]
    fig.legend(handles=handles + class_legend(palette, MATERIALS), loc="center right", fontsize=8)
    fig.suptitle("On-board streaming pipeline (color + likelihood):\n"
                 "precision (plain) and recall (hatched) per terrain class", fontsize=11)
    fig.supxlabel("terrain class", fontsize=9)
    fig.tight_layout(rect=(0, 0, 1.0 - 1.6 / width_in, 1))
    save(plt, fig, out, written)


# --- birdseye_<s>.png: the terrain map beside the truth, in metres -------------------------

def scale_bar(ax, metres=1.0):
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar
    ax.add_artist(AnchoredSizeBar(ax.transData, metres, f"{metres:g} m", "lower left", pad=0.4, color="white",
                                  frameon=True, size_vertical=0.04, borderpad=0.6,
                                  fontproperties={"size": 8}))
    ax.artists[-1].patch.set_facecolor("black")
    ax.artists[-1].patch.set_alpha(0.6)


def birdseye(plt, palette, report, row, path, written):
    import numpy as np
    scenario = row["scenario"]
    cell_m = number(row, "cell_m", path)
    forward_min_m = number(row, "forward_min_m", path)
    left_max_m = number(row, "left_max_m", path)
    layers = {k: read_pgm16(os.path.join(report, row[k])) for k in ("map_file", "truth_file")}
    colours = np.array([BIRDSEYE_UNKNOWN] + [palette[m] for m in MATERIALS], dtype=np.uint8)
    h, w = layers["map_file"].shape
    if layers["truth_file"].shape != (h, w):
        raise InputError(f"{path}:{row['_line']}: {row['map_file']} and {row['truth_file']} differ in size")
    for k, a in layers.items():
        if a.max(initial=0) >= len(CLASSES):
            raise InputError(f"{os.path.join(report, row[k])}: value {a.max()} is no TerrainClass (0..4)")
    # Lateral axis: right of the robot positive, so the picture reads as seen from above
    # with the robot walking up the page.
    extent = (-left_max_m - cell_m / 2, -left_max_m + (w - 0.5) * cell_m,
              forward_min_m - cell_m / 2, forward_min_m + (h - 0.5) * cell_m)
    m, t = layers["map_file"], layers["truth_file"]
    agree = np.where(m == 0, 2, np.where(m == t, 0, 1))
    agree_colours = np.array([(235, 235, 235), (200, 40, 200), BIRDSEYE_UNKNOWN], dtype=np.uint8)
    fig, axes = plt.subplots(1, 3, figsize=size(13.0, 5.8), sharey=True)
    panels = [("terrain map (on-board pipeline)", colours[m]), ("ground truth (world)", colours[t]),
              ("map against truth", agree_colours[agree])]
    for ax, (title, img) in zip(axes, panels):
        ax.imshow(img, extent=extent, interpolation="nearest", origin="upper")
        ax.plot([0], [0], marker="^", markersize=9, color="white", markeredgecolor="black")
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("right of the robot (m)")
        scale_bar(ax)
    axes[0].set_ylabel("ahead of the robot (m)")
    import matplotlib.patches as mpatches
    from matplotlib.lines import Line2D
    robot = Line2D([], [], marker="^", linestyle="none", color="white", markeredgecolor="black",
                   label="robot (origin)")
    fig.legend(handles=class_legend(palette, MATERIALS, ("unknown / no label", BIRDSEYE_UNKNOWN)) + [robot],
               title="terrain class (map, truth)", loc="lower left", bbox_to_anchor=(0.06, 0.0), ncol=6,
               fontsize=8)
    fig.legend(handles=[mpatches.Patch(facecolor=rgb(c), edgecolor="black", linewidth=0.5, label=n)
                        for n, c in zip(["agrees", "disagrees", "no label"], agree_colours)],
               title="map against truth", loc="lower right", bbox_to_anchor=(0.99, 0.0), ncol=3, fontsize=8)
    fig.suptitle(f"{scenario}: bird's-eye view at the end of the run, {w * cell_m:g} m x {h * cell_m:g} m, "
                 f"{100 * cell_m:g} cm cells")
    fig.tight_layout(rect=(0, 0.1, 1, 1))
    save(plt, fig, os.path.join(report, f"birdseye_{scenario}.png"), written)


# --- maplayers_<s>_<layer>.png: the terrain map's layers over the run, beside the truth -----

# Negotiability colours (Negotiability values 0..4); not terrain classes, so not the palette.
NEGOTIABILITY = ["unknown", "free", "rough", "obstacle", "gap"]
NEGOTIABILITY_COLOURS = [(60, 60, 60), (120, 200, 120), (240, 170, 40), (210, 40, 40), (120, 40, 160)]
MAPLAYER_COLUMNS = ["x_m", "y_m", "elevation_m", "truth_height_m", "terrain", "truth_terrain", "negotiability",
                    "truth_negotiability"]


def maplayers(plt, palette, path, scenario, report, written):
    import numpy as np
    import matplotlib.patches as mpatches
    rows = read_csv(path, MAPLAYER_COLUMNS)
    if not rows:
        return
    vals = {k: np.array([number(r, k, path) for r in rows]) for k in MAPLAYER_COLUMNS}
    for k, n in (("terrain", len(CLASSES)), ("truth_terrain", len(CLASSES)), ("negotiability", 5),
                 ("truth_negotiability", 5)):
        bad = np.nonzero((vals[k] < 0) | (vals[k] >= n) | (vals[k] != np.round(vals[k])))[0]
        if bad.size:
            raise InputError(f"{path}:{rows[bad[0]]['_line']}: {k}: {vals[k][bad[0]]:g} is not 0..{n - 1}")
    xs, ys = vals["x_m"], vals["y_m"]
    cell = float(np.min(np.diff(np.unique(xs)))) if np.unique(xs).size > 1 else 0.04
    ix = np.round((xs - xs.min()) / cell).astype(int)
    iy = np.round((ys - ys.min()) / cell).astype(int)
    w, h = ix.max() + 1, iy.max() + 1
    extent = (xs.min() - cell / 2, xs.min() + (w - 0.5) * cell, ys.min() - cell / 2, ys.min() + (h - 0.5) * cell)

    def raster(values, fill):
        a = np.full((h, w) + values.shape[1:], fill, dtype=values.dtype)
        a[iy, ix] = values
        return a

    def draw(layer, panels, legend, colourbar=None):
        # Two panels of the data's aspect, 12 in wide at most, each 1.5..4.5 in high.
        span_x, span_y = extent[1] - extent[0], extent[3] - extent[2]
        panel_h = min(4.5, max(1.5, 10.0 * span_y / span_x))
        panel_w = min(12.0, max(4.0, panel_h * span_x / span_y))
        fig, axes = plt.subplots(2, 1, figsize=size(panel_w + 2.0, 2 * panel_h + 2.2), sharex=True)
        im = None
        for ax, (title, img, kw) in zip(axes, panels):
            im = ax.imshow(img, extent=extent, origin="lower", interpolation="nearest", **kw)
            ax.set_title(title, fontsize=10)
            ax.set_ylabel("y (m)")
            ax.set_aspect("equal")
            scale_bar(ax)
        axes[-1].set_xlabel("x (m), odometry frame = world")
        if colourbar is not None:
            fig.colorbar(im, ax=list(axes), label=colourbar, shrink=0.8)
        if legend is not None:
            fig.legend(handles=legend[1], title=legend[0], loc="lower center", ncol=len(legend[1]), fontsize=8)
        fig.suptitle(f"{scenario}: terrain map's {layer} over the run\n"
                     f"(each cell's last state in the window, {100 * cell:g} cm cells)", fontsize=10)
        if colourbar is None:
            fig.tight_layout(rect=(0, 0.08, 1, 1))
        save(plt, fig, os.path.join(report, f"maplayers_{scenario}_{layer}.png"), written)

    # Elevation: one colour scale for map and truth; unobserved cells blank.
    lo = float(min(vals["elevation_m"].min(), vals["truth_height_m"].min()))
    hi = float(max(vals["elevation_m"].max(), vals["truth_height_m"].max()))
    kw = {"cmap": "viridis", "vmin": lo, "vmax": hi if hi > lo else lo + 0.01}
    draw("elevation", [("map: fused height", raster(vals["elevation_m"], np.nan), kw),
                       ("truth: mean surface height of the cell", raster(vals["truth_height_m"], np.nan), kw)],
         None, colourbar="height (m)")
    colours = np.array([BIRDSEYE_UNKNOWN] + [palette[m] for m in MATERIALS], dtype=np.uint8)
    t_map = raster(colours[vals["terrain"].astype(int)], 255)
    t_truth = raster(colours[vals["truth_terrain"].astype(int)], 255)
    draw("terrain", [("map: CRF label (spatio-temporal)", t_map, {}), ("truth: material", t_truth, {})],
         ("terrain class (white: never observed)",
          class_legend(palette, MATERIALS, ("unknown / no label", BIRDSEYE_UNKNOWN))))
    ncol = np.array(NEGOTIABILITY_COLOURS, dtype=np.uint8)
    n_map = raster(ncol[vals["negotiability"].astype(int)], 255)
    n_truth = raster(ncol[vals["truth_negotiability"].astype(int)], 255)
    draw("negotiability", [("map: negotiability", n_map, {}), ("truth: negotiability", n_truth, {})],
         ("negotiability (white: never observed)",
          [mpatches.Patch(facecolor=rgb(c), edgecolor="black", linewidth=0.5, label=n)
           for n, c in zip(NEGOTIABILITY, NEGOTIABILITY_COLOURS)]))


# --- overlay_<s>.png: labelled points over the camera image (Fig. 8) -----------------------

def overlay(plt, palette, report, scenario, written):
    import matplotlib.image as mpimg
    import numpy as np
    path = os.path.join(report, f"overlay_{scenario}.csv")
    rows = read_csv(path, ["u_px", "v_px", "label", "truth"])
    image_path = os.path.join(report, f"camera_{scenario}.png")
    try:
        img = mpimg.imread(image_path)
    except (OSError, ValueError) as e:
        raise InputError(f"{image_path}: cannot read: {e}") from e
    h, w = img.shape[:2]
    u = np.array([number(r, "u_px", path) for r in rows])
    v = np.array([number(r, "v_px", path) for r in rows])
    for r in rows:
        for k in ("label", "truth"):
            if r[k] not in CLASSES:
                raise InputError(f"{path}:{r['_line']}: {k}: '{r[k]}' is no terrain class ({', '.join(CLASSES)})")
    unknown = (255, 255, 255)  # white points over the camera image (report.cpp)
    colour = {c: rgb(palette[c]) if c != "unknown" else rgb(unknown) for c in CLASSES}
    fig, axes = plt.subplots(1, 2, figsize=size(2 * max(4.0, w / 100.0) + 1.0, max(3.0, h / 100.0) + 1.6),
                             sharey=True)
    for ax, key, title in ((axes[0], "label", "labels (batch color + likelihood)"),
                           (axes[1], "truth", "ground truth")):
        ax.imshow(img, extent=(-0.5, w - 0.5, h - 0.5, -0.5))
        ax.scatter(u, v, s=5, c=[colour[r[key]] for r in rows], linewidths=0)
        ax.set_xlim(-0.5, w - 0.5)
        ax.set_ylim(h - 0.5, -0.5)
        ax.set_title(title, fontsize=10)
        ax.set_xlabel("u (px)")
    axes[0].set_ylabel("v (px)")
    correct = sum(1 for r in rows if r["label"] == r["truth"])
    fig.legend(handles=class_legend(palette, MATERIALS, ("unknown", unknown)), title="terrain class",
               loc="lower center", ncol=5, fontsize=8)
    fig.suptitle(f"{scenario}: laser points of the last sweep over its camera image, "
                 f"{correct} of {len(rows)} labelled as the truth\n"
                 "(perspective view: no single metric scale; axes in pixels)", fontsize=10)
    fig.tight_layout(rect=(0, 0.09, 1, 1))
    save(plt, fig, os.path.join(report, f"overlay_{scenario}.png"), written)


# --- Fig. 2: mean intensity against range, one band of one standard deviation -------------

def curves(plt, palette, path, out, title, written):
    rows = read_csv(path, ["material", "bin_lo_m", "bin_hi_m", "mean", "sd"])
    by_material = {}
    for r in rows:
        by_material.setdefault(r["material"], []).append(
            (number(r, "bin_lo_m", path), number(r, "bin_hi_m", path), number(r, "mean", path),
             number(r, "sd", path)))
    if not by_material:
        raise InputError(f"{path}: no fitted bins")
    fig, ax = plt.subplots(figsize=size(9.6, 6.0))
    styles = ["-", "--", ":", "-."]
    fallback = ["#8c00a0", "#00a0a0", "#784614", "#5a5a5a"]
    per_colour = {}
    for i, (name, bins) in enumerate(by_material.items()):
        cls = next((c for c in MATERIALS if c == name.lower()), None)
        rows_of = [r for r in rows if r["material"] == name]
        if cls is None and "terrain" in rows_of[0] and rows_of[0]["terrain"] in MATERIALS:
            cls = rows_of[0]["terrain"]
        colour = rgb(palette[cls]) if cls else fallback[i % len(fallback)]
        style = styles[per_colour.setdefault(colour, 0) % len(styles)]
        per_colour[colour] += 1
        # Break the curve where a bin is missing (the material is unknown at that range).
        segments, seg = [], []
        for lo, hi, mean, sd in sorted(bins):
            if seg and lo - seg[-1][1] > 1e-9 * max(1.0, abs(lo)) + 1e-6:
                segments.append(seg)
                seg = []
            seg.append((lo, hi, mean, sd))
        segments.append(seg)
        for k, s in enumerate(segments):
            x = [(lo + hi) / 2 for lo, hi, *_ in s]
            mean = [m for *_, m, _ in s]
            sd = [d for *_, d in s]
            ax.fill_between(x, [m - d for m, d in zip(mean, sd)], [m + d for m, d in zip(mean, sd)], color=colour,
                            alpha=0.18, linewidth=0)
            label = (f"{name} ({cls})" if cls and cls != name.lower() else name) if k == 0 else None
            # A bin alone between gaps is a point, not a line: mark it.
            ax.plot(x, mean, style, color=colour, linewidth=1.6, label=label, marker="o" if len(s) == 1 else None,
                    markersize=4)
    import matplotlib.patches as mpatches
    handles, _ = ax.get_legend_handles_labels()
    handles.append(mpatches.Patch(facecolor="grey", alpha=0.3, label="1 sd band"))
    ax.legend(handles=handles, title="material", loc="upper right", fontsize=9)
    ax.set_xlabel("range (m)")
    ax.set_ylabel("intensity (UTM-30LX raw units)")
    ax.grid(True, color="#e1e1e1")
    ax.set_axisbelow(True)
    ax.set_title(title or "Fig. 2: mean intensity against range per material, one standard deviation band")
    fig.tight_layout()
    save(plt, fig, out, written)


# --- the report directory -------------------------------------------------------------------

def render_report(plt, palette, report):
    written = []
    metrics = os.path.join(report, "metrics.csv")
    if os.path.exists(metrics):
        chart_accuracy(plt, metrics_table(metrics), os.path.join(report, "chart.png"), written)
        chart_classes(plt, palette, metrics, os.path.join(report, "chart_classes.png"), written)
    index = os.path.join(report, "birdseye.csv")
    if os.path.exists(index):
        for row in read_csv(index, ["scenario", "map_file", "truth_file", "cell_m", "forward_min_m", "left_max_m"]):
            birdseye(plt, palette, report, row, index, written)
    for name in sorted(os.listdir(report)):
        m = re.fullmatch(r"overlay_(.+)\.csv", name)
        if m:
            overlay(plt, palette, report, m.group(1), written)
        m = re.fullmatch(r"maplayers_(.+)\.csv", name)
        if m:
            maplayers(plt, palette, os.path.join(report, name), m.group(1), report, written)
        m = re.fullmatch(r"curves_(.+)\.csv", name)
        if m:
            curves(plt, palette, os.path.join(report, name), os.path.join(report, f"curves_{m.group(1)}.png"),
                   f"{m.group(1)}: the bench's intensity model (Fig. 2), mean intensity against range", written)
    if not written:
        raise InputError(f"{report}: no figure data (metrics.csv, birdseye.csv, overlay_*.csv, curves_*.csv)")
    return written


def main(argv):
    ap = argparse.ArgumentParser(prog=PROG, description=__doc__.split("\n\n")[0],
                                 formatter_class=argparse.RawDescriptionHelpFormatter,
                                 epilog="exit status: 0 done, 1 bad input or write failure, 2 usage error, "
                                        "3 matplotlib missing (python3-matplotlib)")
    ap.add_argument("report", nargs="?", metavar="REPORT_DIR", help="a footing-bench --report directory")
    ap.add_argument("--curves", metavar="SUMMARY.csv", help="footing-train --summary output: draw Fig. 2")
    ap.add_argument("--out", metavar="FILE.png", help="with --curves: the picture to write")
    ap.add_argument("--title", help="with --curves: the figure's title")
    a = ap.parse_args(argv)
    if (a.report is None) == (a.curves is None):
        ap.error("give either REPORT_DIR or --curves SUMMARY.csv --out FILE.png")
    if a.curves is not None and a.out is None:
        ap.error("--curves needs --out FILE.png")
    plt = load_matplotlib()
    try:
        palette = read_palette()
        if a.curves is not None:
            written = []
            curves(plt, palette, a.curves, a.out, a.title, written)
            print(f"figures: wrote {a.out}")
        else:
            if not os.path.isdir(a.report):
                raise InputError(f"{a.report}: not a directory")
            written = render_report(plt, palette, a.report)
            print(f"figures: wrote {len(written)} into {a.report}: {' '.join(written)}")
    except InputError as e:
        print(f"{PROG}: {e}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
