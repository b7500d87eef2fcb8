# Outdoor3 (after the paper's Outdoor3: 45 s, 43 clouds, pushed at about 0.75 m/s).
# Late afternoon, low sun, long shadows: across a lawn, over a steel plate onto a
# sidewalk, past a beach-volleyball sand court and back onto grass.
name: outdoor3
seed: 103

ground:
  default_material: grass
  slope: [0.01, 0.0]        # a gentle rise
  edge_roughness_m: 0.04
  waves:
    - {amplitude_m: 0.025, wavelength_m: 4.4, direction_rad: 1.2}
    - {amplitude_m: 0.012, wavelength_m: 1.7, direction_rad: 0.1, phase_rad: 0.9}

patches:
  - material: concrete
    polygon: [[6.0, -6.0], [8.0, -6.0], [8.0, 6.0], [6.0, 6.0]]
  - material: metal        # steel plate at the kerb
    polygon: [[5.3, -0.7], [6.3, -0.7], [6.3, 0.5], [5.3, 0.5]]
  - material: concrete     # the sidewalk the robot follows
    polygon: [[8.0, -0.8], [20.0, -0.8], [20.0, 0.8], [8.0, 0.8]]
  - material: sand         # the court
    polygon: [[12.0, -8.0], [20.0, -8.0], [20.0, -0.8], [12.0, -0.8]]
  - material: metal
    polygon: [[11.330, 0.200], [11.314, 0.302], [11.267, 0.394], [11.194, 0.467], [11.102, 0.514], [11.000, 0.530], [10.898, 0.514], [10.806, 0.467], [10.733, 0.394], [10.686, 0.302], [10.670, 0.200], [10.686, 0.098], [10.733, 0.006], [10.806, -0.067], [10.898, -0.114], [11.000, -0.130], [11.102, -0.114], [11.194, -0.067], [11.267, 0.006], [11.314, 0.098]]
  - material: sand         # sand blown over the sidewalk
    polygon: [[15.0, -0.8], [17.0, -0.8], [16.5, 0.1], [15.5, 0.0]]
  - material: grass
    polygon: [[20.0, -6.0], [40.0, -6.0], [40.0, 6.0], [20.0, 6.0]]
  - material: metal
    polygon: [[26.0, -0.5], [26.8, -0.5], [26.8, 0.5], [26.0, 0.5]]

obstacles:
  - {shape: cylinder, material: metal, center_m: [13.0, -0.9], radius_m: 0.05, height_m: 2.4}  # net post
  - {shape: cylinder, material: metal, center_m: [19.0, -0.9], radius_m: 0.05, height_m: 2.4}
  - {shape: box, material: concrete, center_m: [23.0, 1.8], size_m: [0.6, 0.6, 0.5], yaw_rad: 0.5}
  - {shape: cylinder, material: grass, center_m: [3.0, 2.0], radius_m: 0.6, height_m: 1.2}      # a bush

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
  period_s: 2.09   # one cloud per sweep (half a period): 43 clouds in 45 s, as the paper's Outdoor3
  profile: triangle

robot:
  start_m: [0.0, 0.0]
  heading_rad: 0.0
  speed_mps: 0.75
  bobbing: {amplitude_m: 0.018, frequency_hz: 2.0, pitch_amplitude_rad: 0.025}

lighting:
  sun_azimuth_rad: 2.6
  sun_elevation_rad: 0.35
  sun_intensity: 1.0
  ambient: 0.35
  shade:
    - strength: 0.8        # a tree's long shadow across the lawn
      polygon: [[1.0, -4.0], [4.0, -3.5], [4.5, 3.0], [2.0, 2.5]]
