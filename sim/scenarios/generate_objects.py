#!/usr/bin/python3
"""Writes issue 19's object scenarios, object_park.yaml and object_street.yaml.

Each object's size, surface and place is drawn once, uniformly from the physical ranges of
docs/simulation.md ("Object classes and their variation"), with a fixed seed, so the files
are reproducible: `/usr/bin/python3 sim/scenarios/generate_objects.py` rewrites them. Nothing
here is chosen to make a figure pass.
"""

import math
import pathlib
import random

HERE = pathlib.Path(__file__).resolve().parent
ROUTE_M = (2.0, 50.0)  # objects along x in this stretch; the robot walks x = 0 .. ~52


def u(rng, lo, hi, digits=3):
    return round(rng.uniform(lo, hi), digits)


def side_y(rng, side, lo, hi):
    return round(side * rng.uniform(lo, hi), 2)


def slots(rng, items):
    """Spreads (kind, side) items along the route, each side on its own, with a little jitter."""
    out = []
    for side in (1, -1):
        mine = [k for k, s in items if s == side]
        rng.shuffle(mine)
        step = (ROUTE_M[1] - ROUTE_M[0]) / len(mine)
        for i, kind in enumerate(mine):
            x = ROUTE_M[0] + (i + 0.5) * step + rng.uniform(-0.1, 0.1) * step
            out.append((kind, side, round(x, 2)))
    return out


def post(rng, x, side, lamp):
    if lamp:  # lamp post: 0.10-0.15 m across, 3.5-6 m tall, painted steel
        r, h, y = u(rng, 0.05, 0.075), u(rng, 3.5, 6.0, 2), side_y(rng, side, 1.4, 2.4)
        return (f"  - {{shape: post, material: metal, surface: painted, center_m: [{x}, {y}], "
                f"radius_m: {r}, height_m: {h}}}  # lamp post")
    # bollard: 0.10-0.20 m across, 0.8-1.1 m tall; steel (painted) or timber
    r, h, y = u(rng, 0.05, 0.10), u(rng, 0.8, 1.1, 2), side_y(rng, side, 1.1, 2.0)
    if rng.random() < 0.5:
        return (f"  - {{shape: post, material: metal, surface: painted, center_m: [{x}, {y}], "
                f"radius_m: {r}, height_m: {h}}}  # bollard, steel")
    return (f"  - {{shape: post, material: sand, center_m: [{x}, {y}], radius_m: {r}, height_m: {h}}}"
            f"  # bollard, timber")


def trunk(rng, x, side):  # 0.2-0.6 m across, 3-8 m to the crown (the trunk only)
    r, h, y = u(rng, 0.10, 0.30), u(rng, 3.0, 8.0, 2), side_y(rng, side, 2.0, 4.5)
    return f"  - {{shape: trunk, material: sand, center_m: [{x}, {y}], radius_m: {r}, height_m: {h}}}"


def rock(rng, x, side):  # 0.15-0.6 m across, rising 35-65 % of its larger side
    a, b = u(rng, 0.15, 0.6, 2), u(rng, 0.15, 0.6, 2)
    z = round(max(a, b) * rng.uniform(0.35, 0.65), 2)
    y = side_y(rng, side, 1.2, 4.0)
    return (f"  - {{shape: rock, material: concrete, surface: stone, center_m: [{x}, {y}], "
            f"size_m: [{a}, {b}, {z}], yaw_rad: {u(rng, 0.0, 3.14, 2)}, irregularity: {u(rng, 0.1, 0.35, 2)}}}")


def bench(rng, x, side):
    """1.5-1.8 m long, 0.40-0.45 m deep, seat 0.42-0.46 m; facing the path; 3 in 4 with a backrest."""
    y = side_y(rng, side, 1.6, 2.6)
    yaw = round(math.pi if side > 0 else 0.0, 4)  # local +y (the front) toward the path
    metal = rng.random() < 0.35
    material, surface = ("metal", "painted") if metal else ("sand", "wood")
    back = "true" if rng.random() < 0.75 else "false"
    return (f"  - {{shape: bench, material: {material}, surface: {surface}, center_m: [{x}, {y}], "
            f"yaw_rad: {yaw}, length_m: {u(rng, 1.5, 1.8, 2)}, depth_m: {u(rng, 0.40, 0.45)}, "
            f"seat_height_m: {u(rng, 0.42, 0.46)}, backrest: {back}}}")


def wall(rng, x, side, fence):
    """Garden walls 0.1-0.3 m thick, 0.4-2 m tall; post-and-rail fences 0.8-1.5 m; 3-7 m long."""
    length = u(rng, 3.0, 7.0, 2)
    y = side_y(rng, side, 4.8, 5.8)
    a, b = round(x - length / 2, 2), round(x + length / 2, 2)
    if fence:
        return (f"  - {{shape: fence, material: sand, from_m: [{a}, {y}], to_m: [{b}, {y}], "
                f"height_m: {u(rng, 0.8, 1.5, 2)}, post_spacing_m: {u(rng, 1.5, 2.5, 2)}, "
                f"post_width_m: {u(rng, 0.08, 0.12)}, thickness_m: {u(rng, 0.025, 0.04)}, rails: {rng.choice([2, 3])}}}")
    return (f"  - {{shape: wall, material: concrete, from_m: [{a}, {y}], to_m: [{b}, {y}], "
            f"thickness_m: {u(rng, 0.1, 0.3)}, height_m: {u(rng, 0.4, 2.0, 2)}}}")


def bush(rng, x, side):
    """0.4-1.5 m across and tall; a shrub's mu 2-3.5 per m (docs/simulation.md, Vegetation)."""
    r = u(rng, 0.2, 0.75)
    y = side_y(rng, side, 1.4 + r, 3.2 + r)
    return (f"  - {{kind: bush, shape: cylinder, center_m: [{x}, {y}], radius_m: {r}, "
            f"height_m: {u(rng, 0.4, 1.5, 2)}, density_per_m: {u(rng, 2.0, 3.5, 2)}, "
            f"stem_spread_m: {u(rng, 0.03, 0.06)}, min_coverage: 0.15}}")


def scene(name, seed, counts, header, ground, patches, camera_pitch, lighting):
    rng = random.Random(seed)
    items = []
    for kind, n in counts.items():
        for i in range(n):
            items.append((kind, 1 if i % 2 == 0 else -1))
    walls = [(k, s) for k, s in items if k in ("wall", "fence")]
    near = [(k, s) for k, s in items if k not in ("wall", "fence")]
    obstacles, vegetation = [], []
    for kind, side, x in slots(rng, near):
        if kind == "bush":
            vegetation.append(bush(rng, x, side))
        elif kind in ("bollard", "lamp"):
            obstacles.append(post(rng, x, side, kind == "lamp"))
        else:
            obstacles.append({"trunk": trunk, "rock": rock, "bench": bench}[kind](rng, x, side))
    for kind, side, x in slots(rng, walls):
        obstacles.append(wall(rng, x, side, kind == "fence"))
    text = header + f"name: {name}\nseed: {seed}\n\n" + ground + "\n" + patches + "\n"
    text += "vegetation:\n" + "\n".join(vegetation) + "\n\nobstacles:\n" + "\n".join(obstacles) + "\n"
    text += f"""
sensor:
  tilt_axis_m: [0.10, 0.0, 0.38]
  laser_offset_m: [0.0, 0.0, 0.0]
  camera:
    position_m: [0.10, 0.0, 0.43]
    rpy_rad: [0.0, {camera_pitch}, 0.0]
    width_px: 640
    height_px: 480
    fx: 530.0
    fy: 530.0
    cx: 319.5
    cy: 239.5
    distortion: {{model: plumb_bob, k1: -0.12, k2: 0.03, p1: 0.0005, p2: -0.0003, k3: 0.0}}
    noise_sigma: 2.0

tilt:
  min_rad: 0.08
  max_rad: 0.75
  period_s: 2.0
  profile: triangle

robot:
  start_m: [0.0, 0.0]
  heading_rad: 0.0
  speed_mps: 0.6
  bobbing: {{amplitude_m: 0.012, frequency_hz: 1.7, pitch_amplitude_rad: 0.015}}

""" + lighting
    (HERE / f"{name}.yaml").write_text(text)


PARK_HEADER = """\
# object_park (issue 19): a park path, a route for localisation. The robot walks +x at 0.6 m/s
# along a gravel path 2 m wide (x = 0 .. 52 m: about 87 s) across a lawn. Either side, within
# 1-6 m of its line: tree trunks, bushes, benches facing the path, rocks, lamp posts and
# bollards, and further out garden walls and post-and-rail fences; several of every class.
# Written by generate_objects.py: sizes and places drawn uniformly from the physical ranges of
# docs/simulation.md ("Object classes and their variation"), seed as below.
"""

STREET_HEADER = """\
# object_street (issue 19): a pavement, a route for localisation. The robot walks +x at
# 0.6 m/s along a concrete pavement 3 m wide (x = 0 .. 52 m: about 87 s); a tarmac-like
# strip (concrete) and a sandy verge beyond. Either side, within 1-6 m of its line: bollards
# and lamp posts, street trees, shrubs in beds, benches facing the pavement, decorative
# boulders, and further out garden walls and fences; several of every class.
# Written by generate_objects.py: sizes and places drawn uniformly from the physical ranges of
# docs/simulation.md ("Object classes and their variation"), seed as below.
"""

if __name__ == "__main__":
    scene("object_park", 191,
          {"trunk": 6, "bush": 6, "bench": 4, "rock": 6, "lamp": 4, "bollard": 2, "wall": 2, "fence": 2},
          PARK_HEADER,
          """ground:
  default_material: grass
  edge_roughness_m: 0.03
  waves:
    - {amplitude_m: 0.010, wavelength_m: 3.9, direction_rad: 0.5}
    - {amplitude_m: 0.004, wavelength_m: 1.4, direction_rad: 2.1, phase_rad: 0.3}
""",
          """patches:
  - material: sand      # the gravel path
    polygon: [[-5.0, -1.0], [60.0, -1.0], [60.0, 1.0], [-5.0, 1.0]]
""",
          0.50,
          """lighting:
  sun_azimuth_rad: 0.9
  sun_elevation_rad: 0.85
  sun_intensity: 0.9
  ambient: 0.42
  cloud_period_s: 30.0
  cloud_depth: 0.4
""")
    scene("object_street", 192,
          {"bollard": 4, "lamp": 3, "trunk": 4, "bush": 4, "bench": 4, "rock": 4, "wall": 3, "fence": 2},
          STREET_HEADER,
          """ground:
  default_material: concrete
  edge_roughness_m: 0.01
  waves:
    - {amplitude_m: 0.004, wavelength_m: 5.0, direction_rad: 0.2}
""",
          """patches:
  - material: sand      # the verge left of the pavement
    polygon: [[-5.0, 3.0], [60.0, 3.0], [60.0, 7.0], [-5.0, 7.0]]
  - material: grass     # the planted strip right of the pavement
    polygon: [[-5.0, -1.5], [60.0, -1.5], [60.0, -4.0], [-5.0, -4.0]]
""",
          0.50,
          """lighting:
  sun_azimuth_rad: -0.7
  sun_elevation_rad: 0.7
  sun_intensity: 0.85
  ambient: 0.45
""")
