# object_park (issue 19): a park path, a route for localisation. The robot walks +x at 0.6 m/s
# along a gravel path 2 m wide (x = 0 .. 52 m: about 87 s) across a lawn. Either side, within
# 1-6 m of its line: tree trunks, bushes, benches facing the path, rocks, lamp posts and
# bollards, and further out garden walls and post-and-rail fences; several of every class.
# Written by generate_objects.py: sizes and places drawn uniformly from the physical ranges of
# docs/simulation.md ("Object classes and their variation"), seed as below.
name: object_park
seed: 191

ground:
  default_material: grass
  edge_roughness_m: 0.03
  waves:
    - {amplitude_m: 0.010, wavelength_m: 3.9, direction_rad: 0.5}
    - {amplitude_m: 0.004, wavelength_m: 1.4, direction_rad: 2.1, phase_rad: 0.3}

patches:
  - material: sand      # the gravel path
    polygon: [[-5.0, -1.0], [60.0, -1.0], [60.0, 1.0], [-5.0, 1.0]]

vegetation:
  - {kind: bush, shape: cylinder, center_m: [7.08, 1.81], radius_m: 0.397, height_m: 1.0, density_per_m: 2.07, stem_spread_m: 0.057, min_coverage: 0.15}
  - {kind: bush, shape: cylinder, center_m: [17.58, 2.56], radius_m: 0.702, height_m: 0.54, density_per_m: 2.12, stem_spread_m: 0.056, min_coverage: 0.15}
  - {kind: bush, shape: cylinder, center_m: [20.94, 2.32], radius_m: 0.446, height_m: 0.71, density_per_m: 3.43, stem_spread_m: 0.041, min_coverage: 0.15}
  - {kind: bush, shape: cylinder, center_m: [20.62, -2.69], radius_m: 0.251, height_m: 0.69, density_per_m: 2.06, stem_spread_m: 0.042, min_coverage: 0.15}
  - {kind: bush, shape: cylinder, center_m: [31.06, -2.36], radius_m: 0.275, height_m: 0.52, density_per_m: 3.37, stem_spread_m: 0.058, min_coverage: 0.15}
  - {kind: bush, shape: cylinder, center_m: [44.56, -3.77], radius_m: 0.727, height_m: 1.43, density_per_m: 2.39, stem_spread_m: 0.037, min_coverage: 0.15}

obstacles:
  - {shape: trunk, material: sand, center_m: [3.99, 2.94], radius_m: 0.155, height_m: 3.43}
  - {shape: rock, material: concrete, surface: stone, center_m: [10.48, 3.1], size_m: [0.39, 0.41, 0.15], yaw_rad: 1.71, irregularity: 0.32}
  - {shape: trunk, material: sand, center_m: [13.91, 2.85], radius_m: 0.265, height_m: 4.03}
  - {shape: bench, material: sand, surface: wood, center_m: [24.51, 2.16], yaw_rad: 3.1416, length_m: 1.53, depth_m: 0.423, seat_height_m: 0.446, backrest: true}
  - {shape: bench, material: metal, surface: painted, center_m: [27.39, 1.88], yaw_rad: 3.1416, length_m: 1.69, depth_m: 0.434, seat_height_m: 0.428, backrest: true}
  - {shape: trunk, material: sand, center_m: [31.15, 2.89], radius_m: 0.238, height_m: 6.08}
  - {shape: rock, material: concrete, surface: stone, center_m: [34.78, 1.36], size_m: [0.18, 0.19, 0.12], yaw_rad: 1.73, irregularity: 0.26}
  - {shape: post, material: metal, surface: painted, center_m: [38.25, 1.52], radius_m: 0.051, height_m: 5.31}  # lamp post
  - {shape: post, material: metal, surface: painted, center_m: [41.29, 1.87], radius_m: 0.068, height_m: 1.08}  # bollard, steel
  - {shape: rock, material: concrete, surface: stone, center_m: [44.77, 2.96], size_m: [0.52, 0.35, 0.32], yaw_rad: 1.67, irregularity: 0.26}
  - {shape: post, material: metal, surface: painted, center_m: [48.52, 2.17], radius_m: 0.051, height_m: 3.75}  # lamp post
  - {shape: trunk, material: sand, center_m: [3.69, -3.67], radius_m: 0.2, height_m: 4.21}
  - {shape: post, material: sand, center_m: [7.12, -1.52], radius_m: 0.059, height_m: 1.07}  # bollard, timber
  - {shape: bench, material: sand, surface: wood, center_m: [10.59, -2.14], yaw_rad: 0.0, length_m: 1.54, depth_m: 0.416, seat_height_m: 0.435, backrest: false}
  - {shape: rock, material: concrete, surface: stone, center_m: [13.9, -3.34], size_m: [0.56, 0.21, 0.21], yaw_rad: 2.05, irregularity: 0.14}
  - {shape: bench, material: sand, surface: wood, center_m: [17.62, -2.56], yaw_rad: 0.0, length_m: 1.61, depth_m: 0.445, seat_height_m: 0.434, backrest: true}
  - {shape: post, material: metal, surface: painted, center_m: [24.53, -1.91], radius_m: 0.074, height_m: 4.5}  # lamp post
  - {shape: trunk, material: sand, center_m: [27.71, -3.31], radius_m: 0.156, height_m: 7.11}
  - {shape: rock, material: concrete, surface: stone, center_m: [34.48, -2.4], size_m: [0.36, 0.28, 0.13], yaw_rad: 0.34, irregularity: 0.35}
  - {shape: rock, material: concrete, surface: stone, center_m: [37.67, -3.04], size_m: [0.34, 0.3, 0.13], yaw_rad: 0.94, irregularity: 0.3}
  - {shape: post, material: metal, surface: painted, center_m: [41.3, -1.67], radius_m: 0.063, height_m: 4.27}  # lamp post
  - {shape: trunk, material: sand, center_m: [47.96, -4.4], radius_m: 0.288, height_m: 5.11}
  - {shape: wall, material: concrete, from_m: [10.62, 4.81], to_m: [14.88, 4.81], thickness_m: 0.248, height_m: 0.97}
  - {shape: fence, material: sand, from_m: [36.55, 5.26], to_m: [42.54, 5.26], height_m: 0.84, post_spacing_m: 1.54, post_width_m: 0.109, thickness_m: 0.036, rails: 3}
  - {shape: fence, material: sand, from_m: [12.47, -4.86], to_m: [18.07, -4.86], height_m: 1.14, post_spacing_m: 2.31, post_width_m: 0.119, thickness_m: 0.038, rails: 3}
  - {shape: wall, material: concrete, from_m: [36.3, -5.7], to_m: [42.56, -5.7], thickness_m: 0.126, height_m: 0.76}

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
  sun_azimuth_rad: 0.9
  sun_elevation_rad: 0.85
  sun_intensity: 0.9
  ambient: 0.42
  cloud_period_s: 30.0
  cloud_depth: 0.4
