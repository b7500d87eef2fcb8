#!/usr/bin/python3
"""Footing's Felzenszwalb segmentation against its peers, in one run.

Runs footing-segment, scikit-image's felzenszwalb and (when python3-opencv has ximgproc)
OpenCV's GraphSegmentation on scikit-image's sample photos, brought to 640x480 (scaled to
cover, centre-cropped). Prints per photo: median and min times, the ratio of each peer's
median to ours, and the variation of information (Meila 2007, bits) between our labels
and scikit-image's. Exits 1 when any photo's VI exceeds --max-vi.

footing-segment times itself (segmentation only); peers are timed around the Python call.
OpenCV's GraphSegmentation uses a 4-neighbour grid, so its labels differ and no VI is
given for it. --half adds footing-segment at --scale 0.5 (perception.segment_scale): its
time, its speed-up over scale 1, and its VI to scikit-image at full size (information only:
--max-vi applies to scale 1). --threads N adds footing-segment --threads N (smoothing, edge
weights and the sort on N threads, the merges on one; FelzenszwalbParams::threads): its wall
time, the paired speed-up over one thread in the same process (--paired-one-thread: 1 and N
threads back to back, each round), the peers' times over it, and its VI to the one-thread
labels (must be 0: fails above --max-vi-threads, default 0) and to scikit-image (--max-vi).
--bands N adds footing-segment --bands N (N bands segmented apart and joined at their seams,
approximate): its time, its speed-up over the one-thread run and its VI to the one-thread labels
(information only). Exit status: 0 agreement within the limits, 1 not, 77 peers not installed.
"""
import argparse
import os
import statistics
import subprocess
import sys
import tempfile
import time

import numpy as np

PHOTOS = ["astronaut.png", "chelsea.png", "coffee.png", "rocket.jpg", "motorcycle_left.png",
          "hubble_deep_field.jpg", "retina.jpg", "brick.png", "grass.png", "gravel.png"]
QUICK_PHOTOS = ["astronaut.png", "coffee.png"]


def skimage_data_dir():
    import skimage
    return os.path.join(os.path.dirname(skimage.__file__), "data")


def to_640x480(img):
    """Scale so the image covers 640x480 (area filter when shrinking), then crop the centre."""
    import cv2
    if img.ndim == 2:
        img = np.stack([img] * 3, axis=-1)
    img = np.ascontiguousarray(img[..., :3])
    h, w = img.shape[:2]
    s = max(640.0 / w, 480.0 / h)
    size = (max(640, int(round(w * s))), max(480, int(round(h * s))))
    img = cv2.resize(img, size, interpolation=cv2.INTER_AREA if s < 1 else cv2.INTER_LINEAR)
    h, w = img.shape[:2]
    y, x = (h - 480) // 2, (w - 640) // 2
    return np.ascontiguousarray(img[y:y + 480, x:x + 640])


def variation_of_information(a, b):
    """VI(A,B) = H(A|B) + H(B|A) in bits, over the pixels (Meila, J. Multivariate Anal. 2007)."""
    a = np.unique(a.ravel(), return_inverse=True)[1].astype(np.int64)
    b = np.unique(b.ravel(), return_inverse=True)[1].astype(np.int64)
    n = a.size
    joint = np.unique(a * (int(b.max()) + 1) + b, return_counts=True)[1] / n

    def entropy(p):
        p = p[p > 0]
        return float(-(p * np.log2(p)).sum())

    return 2.0 * entropy(joint) - entropy(np.bincount(a) / n) - entropy(np.bincount(b) / n)


def read_pgm16(path):
    with open(path, "rb") as f:
        data = f.read()
    fields, pos = [], 0
    while len(fields) < 4:  # magic, width, height, maxval; no comments in our files
        while data[pos:pos + 1].isspace():
            pos += 1
        start = pos
        while not data[pos:pos + 1].isspace():
            pos += 1
        fields.append(data[start:pos])
    if fields[0] != b"P5" or int(fields[3]) != 65535:
        raise ValueError(f"{path}: not a 16-bit P5 PGM")
    w, h = int(fields[1]), int(fields[2])
    return np.frombuffer(data[pos + 1:pos + 1 + 2 * w * h], dtype=">u2").reshape(h, w)


def time_call(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append((time.perf_counter() - t0) * 1e3)
    return statistics.median(times), min(times), out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("footing_segment", help="path of the built footing-segment binary")
    ap.add_argument("--sigma", type=float, default=0.5)
    ap.add_argument("--k", type=float, default=300.0)
    ap.add_argument("--min-size", type=int, default=50)
    ap.add_argument("--repeat", type=int, default=11, help="runs per photo and program (median)")
    ap.add_argument("--peer-repeat", type=int, default=3, help="runs per photo for the peers")
    ap.add_argument("--quick", action="store_true", help=f"only {QUICK_PHOTOS}, no timing of peers")
    ap.add_argument("--max-vi", type=float, default=0.05, help="fail when VI exceeds this (bits)")
    ap.add_argument("--half", action="store_true",
                    help="also run footing-segment --scale 0.5 and report its time and VI to scikit-image")
    ap.add_argument("--threads", type=int, default=0, metavar="N",
                    help="also run footing-segment --threads N and report its time, speed-up and VI")
    ap.add_argument("--max-vi-threads", type=float, default=0.0,
                    help="fail when the --threads labels' VI to the one-thread labels exceeds this (bits)")
    ap.add_argument("--bands", type=int, default=0, metavar="N",
                    help="also run footing-segment --bands N (approximate) and report its time, speed-up and VI")
    ap.add_argument("--save-crops", metavar="DIR",
                    help="also write each 640x480 crop to DIR/NAME.ppm (inputs for bench/segmentation/ab/ab.sh)")
    args = ap.parse_args()

    try:
        import cv2
        import skimage.io
        from skimage.segmentation import felzenszwalb
    except ImportError as e:  # ctest treats 77 as "skipped"
        print(f"skipped: {e} (install python3-skimage and python3-opencv)")
        return 77

    data_dir = skimage_data_dir()
    have_ximgproc = hasattr(cv2, "ximgproc")
    if not have_ximgproc:
        print("note: cv2.ximgproc missing (python3-opencv without contrib): OpenCV peer skipped")
    photos = QUICK_PHOTOS if args.quick else PHOTOS
    print(f"sigma={args.sigma} k={args.k} min_size={args.min_size} repeat={args.repeat} "
          f"peer_repeat={args.peer_repeat} images=640x480 from {data_dir}")
    header = f"{'photo':24s} {'ours_ms':>8s} {'skimage_ms':>10s} {'ratio_sk':>8s}"
    if have_ximgproc and not args.quick:
        header += f" {'opencv_ms':>9s} {'ratio_cv':>8s}"
    header += f" {'segs':>5s} {'segs_sk':>7s} {'VI_bits':>8s}"
    if args.half:
        header += f" {'half_ms':>8s} {'full/half':>9s} {'VI_half':>8s}"
    if args.threads:
        header += f" {'mt_ms':>8s} {'1t_ms':>8s} {'1t/mt':>6s} {'sk/mt':>6s}"
        if have_ximgproc and not args.quick:
            header += f" {'cv/mt':>6s}"
        header += f" {'VI_1t':>7s} {'VI_mt_sk':>8s}"
    if args.bands:
        header += f" {'band_ms':>8s} {'1t/band':>7s} {'VI_band':>7s}"
    print(header)
    mt_all, mt_1t_all, mt_speedups, mt_vi_1t_worst, mt_vi_sk_worst = [], [], [], 0.0, 0.0
    mt_sk_ratios, mt_cv_ratios, mt_labels_differ = [], [], 0
    band_all, band_speedups, band_vi_worst = [], [], 0.0
    half_all, half_vi_worst = [], 0.0
    worst_vi, ours_all, sk_all, cv_all = 0.0, [], [], []
    with tempfile.TemporaryDirectory() as tmp:
        for name in photos:
            path = os.path.join(data_dir, name)
            if not os.path.exists(path):
                print(f"{name:24s} missing, skipped")
                continue
            img = to_640x480(skimage.io.imread(path))
            ppm = os.path.join(tmp, "in.ppm")
            pgm = os.path.join(tmp, "labels.pgm")
            cv2.imwrite(ppm, img[..., ::-1])
            if args.save_crops:
                os.makedirs(args.save_crops, exist_ok=True)
                cv2.imwrite(os.path.join(args.save_crops, os.path.splitext(name)[0] + ".ppm"), img[..., ::-1])
            cmd = [args.footing_segment, ppm, "--labels", pgm, "--sigma", str(args.sigma),
                   "--k", str(args.k), "--min-size", str(args.min_size), "--repeat", str(args.repeat)]
            out = subprocess.run(cmd, capture_output=True, text=True, check=True).stdout
            line = [l for l in out.splitlines() if l.startswith("segment_ms")][0]
            fields = dict(f.split("=") for f in line.split()[1:])
            ours_ms = float(fields["median"])
            ours = read_pgm16(pgm)
            sk_repeat = 1 if args.quick else args.peer_repeat
            sk_ms, _, sk = time_call(
                lambda: felzenszwalb(img, scale=args.k, sigma=args.sigma, min_size=args.min_size), sk_repeat)
            vi = variation_of_information(ours, sk)
            worst_vi = max(worst_vi, vi)
            ours_all.append(ours_ms)
            sk_all.append(sk_ms)
            row = f"{name:24s} {ours_ms:8.2f} {sk_ms:10.1f} {sk_ms / ours_ms:8.1f}"
            cv_ms = None
            if have_ximgproc and not args.quick:
                gs = cv2.ximgproc.segmentation.createGraphSegmentation(
                    sigma=args.sigma, k=args.k, min_size=args.min_size)
                bgr = np.ascontiguousarray(img[..., ::-1])
                cv_ms, _, _ = time_call(lambda: gs.processImage(bgr), args.peer_repeat)
                cv_all.append(cv_ms)
                row += f" {cv_ms:9.1f} {cv_ms / ours_ms:8.1f}"
            row += f" {int(ours.max()) + 1:5d} {int(sk.max()) + 1:7d} {vi:8.4f}"
            if args.half:
                out = subprocess.run(cmd + ["--scale", "0.5"], capture_output=True, text=True, check=True).stdout
                line = [l for l in out.splitlines() if l.startswith("segment_ms")][0]
                half_ms = float(dict(f.split("=") for f in line.split()[1:])["median"])
                half_vi = variation_of_information(read_pgm16(pgm), sk)
                half_all.append(half_ms)
                half_vi_worst = max(half_vi_worst, half_vi)
                row += f" {half_ms:8.2f} {ours_ms / half_ms:9.2f} {half_vi:8.4f}"
            if args.threads:
                out = subprocess.run(cmd + ["--threads", str(args.threads), "--paired-one-thread"],
                                     capture_output=True, text=True, check=True).stdout
                lines = {l.split()[0]: dict(f.split("=") for f in l.split()[1:])
                         for l in out.splitlines() if l.startswith(("segment_ms", "paired_"))}
                mt_ms = float(lines["segment_ms"]["median"])
                one_ms = float(lines["segment_ms_1t"]["median"])
                speedup = float(lines["paired_1t_over_mt"]["median"])
                mt_labels_differ += lines["paired_1t_over_mt"]["labels"] != "identical"
                mt = read_pgm16(pgm)
                vi_1t = variation_of_information(mt, ours)
                vi_sk = variation_of_information(mt, sk)
                mt_all.append(mt_ms)
                mt_1t_all.append(one_ms)
                mt_speedups.append(speedup)
                mt_sk_ratios.append(sk_ms / mt_ms)
                mt_vi_1t_worst = max(mt_vi_1t_worst, vi_1t)
                mt_vi_sk_worst = max(mt_vi_sk_worst, vi_sk)
                row += f" {mt_ms:8.2f} {one_ms:8.2f} {speedup:6.2f} {sk_ms / mt_ms:6.1f}"
                if cv_ms is not None:
                    mt_cv_ratios.append(cv_ms / mt_ms)
                    row += f" {cv_ms / mt_ms:6.1f}"
                row += f" {vi_1t:7.4f} {vi_sk:8.4f}"
            if args.bands:
                out = subprocess.run(cmd + ["--bands", str(args.bands)], capture_output=True, text=True,
                                     check=True).stdout
                line = [l for l in out.splitlines() if l.startswith("segment_ms")][0]
                band_ms = float(dict(f.split("=") for f in line.split()[1:])["median"])
                vi_band = variation_of_information(read_pgm16(pgm), ours)
                band_all.append(band_ms)
                band_speedups.append(ours_ms / band_ms)
                band_vi_worst = max(band_vi_worst, vi_band)
                row += f" {band_ms:8.2f} {ours_ms / band_ms:7.2f} {vi_band:7.4f}"
            print(row)
    if not ours_all:
        print("no photos found")
        return 1
    summary = (f"median over photos: ours_ms={statistics.median(ours_all):.2f} "
               f"skimage_ms={statistics.median(sk_all):.1f} "
               f"ratio_skimage={statistics.median(sk_all) / statistics.median(ours_all):.1f}")
    if cv_all:
        summary += (f" opencv_ms={statistics.median(cv_all):.1f} "
                    f"ratio_opencv={statistics.median(cv_all) / statistics.median(ours_all):.1f}")
    summary += f" worst_VI_bits={worst_vi:.4f} (limit {args.max_vi})"
    if half_all:
        summary += (f" half_ms={statistics.median(half_all):.2f} "
                    f"full/half={statistics.median(ours_all) / statistics.median(half_all):.2f} "
                    f"worst_VI_half_bits={half_vi_worst:.4f}")
    ok = worst_vi <= args.max_vi
    if mt_all:
        summary += (f" threads={args.threads} mt_ms={statistics.median(mt_all):.2f} "
                    f"1t_ms_same_process={statistics.median(mt_1t_all):.2f} "
                    f"speedup_1t/mt={statistics.median(mt_speedups):.2f} (paired, median over photos) "
                    f"ratio_skimage/mt={statistics.median(mt_sk_ratios):.1f}")
        if mt_cv_ratios:
            summary += f" ratio_opencv/mt={statistics.median(mt_cv_ratios):.1f}"
        summary += (f" worst_VI_mt_to_1t_bits={mt_vi_1t_worst:.4f} (limit {args.max_vi_threads}) "
                    f"photos_with_other_labels_in_process={mt_labels_differ} "
                    f"worst_VI_mt_to_skimage_bits={mt_vi_sk_worst:.4f}")
        ok = (ok and mt_vi_1t_worst <= args.max_vi_threads and mt_labels_differ == 0
              and mt_vi_sk_worst <= args.max_vi)
    if band_all:
        summary += (f" bands={args.bands} band_ms={statistics.median(band_all):.2f} "
                    f"speedup_1t/band={statistics.median(band_speedups):.2f} "
                    f"worst_VI_band_to_1t_bits={band_vi_worst:.4f} (information only)")
    print(summary)
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
