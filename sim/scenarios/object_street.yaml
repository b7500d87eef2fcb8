# object_street (issue 19): a pavement, a route for localisation. The robot walks +x at
# 0.6 m/s along a concrete pavement 3 m wide (x = 0 .. 52 m: about 87 s); a tarmac-like
# strip (concrete) and a sandy verge beyond. Either side, within 1-6 m of its line: bollards
# and lamp posts, street trees, shrubs in beds, benches facing the pavement, decorative
# boulders, and further out garden walls and fences; several of every class.
# Written by generate_objects.py: sizes and places drawn uniformly from the physical ranges of
# docs/simulation.md ("Object classes and their variation"), seed as below.
name: object_street
seed: 192

ground:
  default_material: concrete
  edge_roughness_m: 0.01
  waves:
    - {amplitude_m: 0.004, wavelength_m: 5.0, direction_rad: 0.2}

patches:
  - material: sand      # the verge left of the pavement
    polygon: [[-5.0, 3.0], [60.0, 3.0], [60.0, 7.0], [-5.0, 7.0]]
  - material: grass     # the planted strip right of the pavement
    polygon: [[-5.0, -1.5], [60.0, -1.5], [60.0, -4.0], [-5.0, -4.0]]

vegetation:
  - {kind: bush, shape: cylinder, center_m: [19.74, 2.86], radius_m: 0.538, height_m: 1.33, density_per_m: 3.32, stem_spread_m: 0.031, min_coverage: 0.15}
  - {kind: bush, shape: cylinder, center_m: [35.87, 3.2], radius_m: 0.589, height_m: 0.57, density_per_m: 2.77, stem_spread_m: 0.052, min_coverage: 0.15}
  - {kind: bush, shape: cylinder, center_m: [17.29, -2.74], radius_m: 0.409, height_m: 0.7, density_per_m: 3.43, stem_spread_m: 0.042, min_coverage: 0.15}
  - {kind: bush, shape: cylinder, center_m: [30.1, -3.41], radius_m: 0.462, height_m: 1.3, density_per_m: 2.4, stem_spread_m: 0.042, min_coverage: 0.15}

obstacles:
  - {shape: bench, material: sand, surface: wood, center_m: [3.9, 1.97], yaw_rad: 3.1416, length_m: 1.56, depth_m: 0.407, seat_height_m: 0.432, backrest: false}
  - {shape: post, material: sand, center_m: [8.22, 1.45], radius_m: 0.087, height_m: 1.08}  # bollard, timber
  - {shape: bench, material: metal, surface: painted, center_m: [12.37, 2.28], yaw_rad: 3.1416, length_m: 1.55, depth_m: 0.422, seat_height_m: 0.458, backrest: false}
  - {shape: rock, material: concrete, surface: stone, center_m: [15.75, 3.24], size_m: [0.18, 0.39, 0.24], yaw_rad: 1.46, irregularity: 0.24}
  - {shape: post, material: metal, surface: painted, center_m: [23.96, 2.26], radius_m: 0.055, height_m: 4.32}  # lamp post
  - {shape: post, material: metal, surface: painted, center_m: [28.23, 1.71], radius_m: 0.065, height_m: 4.74}  # lamp post
  - {shape: rock, material: concrete, surface: stone, center_m: [32.31, 3.43], size_m: [0.45, 0.47, 0.3], yaw_rad: 1.83, irregularity: 0.14}
  - {shape: post, material: metal, surface: painted, center_m: [39.83, 1.73], radius_m: 0.063, height_m: 0.99}  # bollard, steel
  - {shape: trunk, material: sand, center_m: [44.16, 2.39], radius_m: 0.184, height_m: 6.92}
  - {shape: trunk, material: sand, center_m: [48.1, 2.92], radius_m: 0.231, height_m: 5.12}
  - {shape: post, material: sand, center_m: [4.41, -1.75], radius_m: 0.089, height_m: 1.05}  # bollard, timber
  - {shape: bench, material: metal, surface: painted, center_m: [8.82, -2.33], yaw_rad: 0.0, length_m: 1.58, depth_m: 0.418, seat_height_m: 0.459, backrest: true}
  - {shape: bench, material: metal, surface: painted, center_m: [12.75, -1.99], yaw_rad: 0.0, length_m: 1.75, depth_m: 0.435, seat_height_m: 0.448, backrest: true}
  - {shape: post, material: metal, surface: painted, center_m: [21.29, -1.66], radius_m: 0.052, height_m: 4.3}  # lamp post
  - {shape: post, material: metal, surface: painted, center_m: [25.9, -1.76], radius_m: 0.093, height_m: 0.86}  # bollard, steel
  - {shape: rock, material: concrete, surface: stone, center_m: [34.9, -3.78], size_m: [0.36, 0.24, 0.14], yaw_rad: 2.8, irregularity: 0.33}
  - {shape: trunk, material: sand, center_m: [39.12, -2.53], radius_m: 0.27, height_m: 5.3}
  - {shape: trunk, material: sand, center_m: [43.8, -2.81], radius_m: 0.127, height_m: 7.43}
  - {shape: rock, material: concrete, surface: stone, center_m: [47.65, -3.37], size_m: [0.44, 0.5, 0.19], yaw_rad: 3.11, irregularity: 0.26}
  - {shape: fence, material: sand, from_m: [6.92, 5.26], to_m: [11.1, 5.26], height_m: 0.86, post_spacing_m: 2.3, post_width_m: 0.086, thickness_m: 0.036, rails: 3}
  - {shape: wall, material: concrete, from_m: [23.93, 5.09], to_m: [27.61, 5.09], thickness_m: 0.169, height_m: 0.64}
  - {shape: wall, material: concrete, from_m: [39.23, 5.17], to_m: [45.48, 5.17], thickness_m: 0.153, height_m: 1.11}
  - {shape: wall, material: concrete, from_m: [8.84, -4.94], to_m: [15.46, -4.94], thickness_m: 0.258, height_m: 1.13}
  - {shape: fence, material: sand, from_m: [33.75, -5.11], to_m: [39.45, -5.11], height_m: 1.49, post_spacing_m: 2.47, post_width_m: 0.081, thickness_m: 0.03, rails: 3}

sensor:
  tilt_axis_m: [0.10, 0.0, 0.38]
  laser_offset_m: [0.0, 0.0, 0.0]
  camera:
    position_m: [0.10, 0.0, 0.43]
    rpy_rad: [0.0, 0.5, 0.0]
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
  speed_mps: 0.6
  bobbing: {amplitude_m: 0.012, frequency_hz: 1.7, pitch_amplitude_rad: 0.015}

lighting:
  sun_azimuth_rad: -0.7
  sun_elevation_rad: 0.7
  sun_intensity: 0.85
  ambient: 0.45
