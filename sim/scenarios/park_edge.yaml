# park_edge (issue 15): the edge of a park. The robot walks along +x at 0.5 m/s on a mown
# grass path (1.6 m wide); left of it the unmown edge, tall grass 0.55 m high, with trees
# (trunks: one at the grass's edge, one in it, one on the lawn right) and a bush; at x = 11.5..14 a tongue of tall grass 0.3 m high (below the sensor)
# crosses the path with a rock hidden in it beside the robot's line; a second rock sits in the
# tall grass on the left. Soft: the grass volumes and the bush; hard: the rocks, the trunks, a
# bench's concrete plinth.
name: park_edge
seed: 151

ground:
  default_material: grass
  edge_roughness_m: 0.03
  waves:
    - {amplitude_m: 0.010, wavelength_m: 3.7, direction_rad: 0.6}
    - {amplitude_m: 0.004, wavelength_m: 1.3, direction_rad: 2.3, phase_rad: 0.7}

patches:
  - material: sand      # a worn track down the middle of the path
    polygon: [[-5.0, -0.25], [30.0, -0.25], [30.0, 0.25], [-5.0, 0.25]]

vegetation:
  # Extinction coefficients: G x leaf area density, G = 0.5 (random stem and blade angles).
  - kind: grass         # the unmown edge, left of the path from y = 1.2: LAD 6 m2/m3
    center_m: [12.5, 3.2]
    size_m: [35.0, 4.0]
    height_m: 0.55
    density_per_m: 3.0
    stem_spread_m: 0.03
    min_coverage: 0.2
  - kind: grass         # the tongue across the path: shorter and denser, LAD 8 m2/m3
    center_m: [12.75, 0.0]
    size_m: [2.5, 2.0]
    yaw_rad: 0.15
    height_m: 0.30
    density_per_m: 4.0
    stem_spread_m: 0.02
    min_coverage: 0.2
  - kind: bush          # a shrub at the edge, LAD 6 m2/m3 of leaves
    shape: cylinder
    center_m: [17.5, 1.6]
    radius_m: 0.7
    height_m: 1.1
    density_per_m: 3.0
    stem_spread_m: 0.05
    min_coverage: 0.15

obstacles:
  # The rock hidden in the tongue of grass, 0.45 m right of the robot's line, 0.22 m high.
  - {shape: rock, material: concrete, surface: stone, center_m: [12.8, -0.45], size_m: [0.5, 0.4, 0.22], yaw_rad: 0.4, irregularity: 0.25}
  # A larger rock in the tall grass on the left.
  - {shape: rock, material: concrete, surface: stone, center_m: [6.5, 1.5], size_m: [0.7, 0.5, 0.35], yaw_rad: -0.3, irregularity: 0.3}
  - {shape: trunk, material: sand, center_m: [9.0, 1.15], radius_m: 0.22, height_m: 5.0}    # at the grass's edge
  - {shape: trunk, material: sand, center_m: [21.0, -1.4], radius_m: 0.3, height_m: 6.0}    # right, on the lawn
  - {shape: trunk, material: sand, center_m: [15.0, 2.4], radius_m: 0.25, height_m: 5.0}    # in the long grass
  - {shape: box, material: concrete, center_m: [24.0, -1.3], size_m: [1.6, 0.45, 0.4]}   # a bench's plinth

sensor:
  tilt_axis_m: [0.10, 0.0, 0.38]   # the paper: sensors 38 cm above the ground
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
  sun_azimuth_rad: 2.2
  sun_elevation_rad: 0.7
  sun_intensity: 0.9
  ambient: 0.40
  cloud_period_s: 30.0
  cloud_depth: 0.4
  shade:
    - strength: 0.6     # the trees' shadow over the edge
      polygon: [[7.5, 0.5], [11.0, 0.5], [11.5, 4.5], [7.0, 4.5]]
