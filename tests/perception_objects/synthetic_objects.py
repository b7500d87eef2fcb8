"""A seeded synthetic object feature table for the forest's tests and speed figure: NOT
the simulated world's features (those come from perception/objects' feature extraction);
only a table with the trainer's CSV shape, classes that overlap a little, so that trees
grow to realistic depths. Per class a mean and a spread per feature, Gaussian."""
import random

FEATURES = ["height_m", "width_m", "depth_m", "points", "intensity_mean", "intensity_std",
            "linearity", "planarity"]
# class: (mean, sd) per feature, in FEATURES' order
CLASS_STATS = {
    "post":  [(1.2, 0.4), (0.10, 0.04), (0.10, 0.04), (60, 25), (0.60, 0.10), (0.08, 0.03), (0.85, 0.08), (0.10, 0.06)],
    "trunk": [(1.6, 0.5), (0.35, 0.12), (0.35, 0.12), (150, 60), (0.40, 0.10), (0.12, 0.04), (0.70, 0.10), (0.20, 0.08)],
    "bush":  [(0.9, 0.3), (1.00, 0.35), (0.90, 0.30), (300, 120), (0.30, 0.08), (0.25, 0.06), (0.25, 0.10), (0.25, 0.10)],
    "bench": [(0.8, 0.1), (1.60, 0.25), (0.55, 0.10), (250, 80), (0.50, 0.12), (0.15, 0.05), (0.45, 0.12), (0.45, 0.12)],
    "wall":  [(1.3, 0.5), (3.00, 1.20), (0.25, 0.10), (500, 200), (0.55, 0.12), (0.10, 0.04), (0.30, 0.12), (0.80, 0.08)],
    "rock":  [(0.4, 0.15), (0.60, 0.25), (0.55, 0.22), (120, 50), (0.45, 0.10), (0.12, 0.04), (0.30, 0.10), (0.30, 0.10)],
}


def write_table(path, rows_per_class, seed, scenarios=("park", "street", "yard")):
    rnd = random.Random(seed)
    with open(path, "w") as f:
        f.write("# synthetic object features (tests/perception_objects/synthetic_objects.py)\n")
        f.write("scenario,run,class," + ",".join(FEATURES) + "\n")
        i = 0
        for c, stats in CLASS_STATS.items():
            for _ in range(rows_per_class):
                values = [max(0.0, rnd.gauss(m, s)) for m, s in stats]
                f.write(f"{scenarios[i % len(scenarios)]},{i % 7},{c}," + ",".join(f"{v:.6g}" for v in values) + "\n")
                i += 1
