# meadow_posts (issue 15): a meadow, the robot standing (as the paper's data) at the origin
# facing +x, nodding its laser. Ahead: a row of wooden fence posts across the view at x = 2.5
# on the mown side, the meadow's long grass beyond them from x = 2.8, a post deeper in it, a
# rock half hidden in it, a bush and a sparse clump of seed heads on the mown side. Soft: the grass volumes and the bush; hard: the posts and the rock.
name: meadow_posts
seed: 153

ground:
  default_material: grass
  edge_roughness_m: 0.03
  waves:
    - {amplitude_m: 0.012, wavelength_m: 3.3, direction_rad: 0.9}
    - {amplitude_m: 0.005, wavelength_m: 1.0, direction_rad: 2.6, phase_rad: 0.4}

patches:
  - material: sand      # a bare patch in front of the robot
    polygon: [[0.6, -0.6], [1.6, -0.7], [1.7, 0.5], [0.7, 0.6]]

vegetation:
  - kind: grass         # the meadow's long grass from x = 2.8: LAD 5 m2/m3
    center_m: [6.3, 0.0]
    size_m: [7.0, 9.0]
    height_m: 0.45
    density_per_m: 2.5
    stem_spread_m: 0.03
    min_coverage: 0.2
  - kind: grass         # a sparse, taller clump of seed heads
    shape: cylinder
    center_m: [1.6, -1.6]
    radius_m: 0.5
    height_m: 0.7
    density_per_m: 1.5
    stem_spread_m: 0.04
    min_coverage: 0.1
  - kind: bush
    shape: cylinder
    center_m: [3.9, 2.0]
    radius_m: 0.6
    height_m: 0.9
    density_per_m: 4.0
    stem_spread_m: 0.05
    min_coverage: 0.15

obstacles:
  # The fence line at x = 2.5: posts 1.25 m apart, 0.9 m high, across the view.
  - {shape: post, material: sand, center_m: [2.5, -2.5], radius_m: 0.06, height_m: 0.9}
  - {shape: post, material: sand, center_m: [2.5, -1.25], radius_m: 0.06, height_m: 0.9}
  - {shape: post, material: sand, center_m: [2.5, 0.0], radius_m: 0.06, height_m: 0.9}
  - {shape: post, material: sand, center_m: [2.5, 1.25], radius_m: 0.06, height_m: 0.9}
  - {shape: post, material: sand, center_m: [2.5, 2.5], radius_m: 0.06, height_m: 0.9}
  - {shape: post, material: sand, center_m: [3.6, -0.6], radius_m: 0.08, height_m: 0.6}   # deeper in the grass
  - {shape: rock, material: concrete, surface: stone, center_m: [3.3, 0.7], size_m: [0.5, 0.45, 0.3], yaw_rad: 0.7, irregularity: 0.3}

sensor:
  tilt_axis_m: [0.10, 0.0, 0.38]
  laser_offset_m: [0.0, 0.0, 0.0]
  camera:
    position_m: [0.10, 0.0, 0.43]
    rpy_rad: [0.0, 0.50, 0.0]
    width_px: 640
    height_px: 480
    fx: 530.0
    fy: 530.0
    cx: 319.5
    cy: 239.5
    distortion: {model: plumb_bob, k1: -0.12, k2: 0.03, p1: 0.0005, p2: -0.0003, k3: 0.0}
    noise_sigma: 2.0

tilt:
  min_rad: 0.08
  max_rad: 0.75
  period_s: 2.0
  profile: triangle

robot:
  start_m: [0.0, 0.0]
  heading_rad: 0.0
  speed_mps: 0.0    # standing, as the paper's data
  bobbing: {amplitude_m: 0.0, frequency_hz: 0.0, pitch_amplitude_rad: 0.0}

lighting:
  sun_azimuth_rad: 1.2
  sun_elevation_rad: 0.9
  sun_intensity: 0.9
  ambient: 0.42
  cloud_period_s: 20.0
  cloud_depth: 0.5
