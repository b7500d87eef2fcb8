# hedge_path (issue 15): a concrete path with a hedge along its left side. The robot walks
# along +x at 0.5 m/s. The hedge (1.3 m high, 1.1 m deep, dense leaves) has a gap at
# x = 12..13 where a tree trunk stands in it; right of the path a low garden wall (0.5 m) and,
# past it, painted bollards and wooden posts. Soft: the hedge and the grass verge's tufts;
# hard: the wall, the trunk, the bollards, the posts.
name: hedge_path
seed: 152

ground:
  default_material: grass
  edge_roughness_m: 0.02
  waves:
    - {amplitude_m: 0.008, wavelength_m: 4.1, direction_rad: 0.3}
    - {amplitude_m: 0.003, wavelength_m: 1.2, direction_rad: 1.9, phase_rad: 0.2}

patches:
  - material: concrete  # the path
    polygon: [[-5.0, -0.8], [30.0, -0.8], [30.0, 0.8], [-5.0, 0.8]]

vegetation:
  - kind: bush          # the hedge, x = 2..12: leaves, LAD 12 m2/m3 (a clipped privet hedge)
    center_m: [7.0, 1.65]
    size_m: [10.0, 1.1]
    height_m: 1.3
    density_per_m: 6.0
    stem_spread_m: 0.04
    min_coverage: 0.15
  - kind: bush          # the hedge, x = 13..26
    center_m: [19.5, 1.65]
    size_m: [13.0, 1.1]
    height_m: 1.3
    density_per_m: 6.0
    stem_spread_m: 0.04
    min_coverage: 0.15
  - kind: grass         # a tuft of long grass at the hedge's foot, spilling onto the path
    center_m: [9.0, 0.95]
    size_m: [1.5, 0.5]
    height_m: 0.35
    density_per_m: 5.0
    stem_spread_m: 0.02
  - kind: grass         # an unmown strip right of the wall
    center_m: [10.0, -1.9]
    size_m: [14.0, 0.8]
    height_m: 0.40
    density_per_m: 3.0
    stem_spread_m: 0.03

obstacles:
  - {shape: trunk, material: sand, center_m: [12.5, 1.7], radius_m: 0.25, height_m: 6.0}   # the tree in the gap
  - {shape: wall, material: concrete, from_m: [3.0, -1.15], to_m: [16.0, -1.15], thickness_m: 0.25, height_m: 0.5}
  - {shape: post, material: metal, surface: painted, center_m: [17.5, -1.1], radius_m: 0.06, height_m: 0.9}
  - {shape: post, material: metal, surface: painted, center_m: [19.0, -1.1], radius_m: 0.06, height_m: 0.9}
  - {shape: post, material: concrete, center_m: [21.0, -1.2], radius_m: 0.05, height_m: 1.1}
  - {shape: post, material: concrete, center_m: [23.0, -1.2], radius_m: 0.05, height_m: 1.1}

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
  speed_mps: 0.5
  bobbing: {amplitude_m: 0.012, frequency_hz: 1.6, pitch_amplitude_rad: 0.015}

lighting:
  sun_azimuth_rad: -0.6
  sun_elevation_rad: 0.8
  sun_intensity: 0.9
  ambient: 0.40
  shade:
    - strength: 0.7     # the hedge's shadow on the path
      polygon: [[2.0, 0.2], [26.0, 0.2], [26.0, 1.1], [2.0, 1.1]]
