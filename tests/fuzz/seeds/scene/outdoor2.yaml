# Outdoor2 (after the paper's Outdoor2: 70 s, 67 clouds, pushed at about 0.75 m/s).
# A long gentle left curve through a park: grass, a sand track,
# concrete crossings, drain covers; clouds pass over the sun every 20 s.
name: outdoor2
seed: 102

ground:
  default_material: grass
  edge_roughness_m: 0.035
  waves:
    - {amplitude_m: 0.020, wavelength_m: 5.1, direction_rad: 0.9}
    - {amplitude_m: 0.010, wavelength_m: 2.3, direction_rad: -0.6, phase_rad: 0.4}
    - {amplitude_m: 0.004, wavelength_m: 0.8, direction_rad: 2.2, phase_rad: 1.3}

patches:
  - material: sand      # a sand track the robot follows at first
    polygon: [[-3.0, -1.0], [14.0, -1.0], [14.0, 1.0], [-3.0, 1.0]]
  - material: concrete  # a plaza
    polygon: [[12.0, -2.5], [22.0, -2.0], [23.0, 8.0], [13.0, 7.0]]
  - material: metal
    polygon: [[16.800, 1.500], [16.785, 1.593], [16.743, 1.676], [16.676, 1.743], [16.593, 1.785], [16.500, 1.800], [16.407, 1.785], [16.324, 1.743], [16.257, 1.676], [16.215, 1.593], [16.200, 1.500], [16.215, 1.407], [16.257, 1.324], [16.324, 1.257], [16.407, 1.215], [16.500, 1.200], [16.593, 1.215], [16.676, 1.257], [16.743, 1.324], [16.785, 1.407]]
  - material: metal     # a drainage grate
    polygon: [[19.0, 2.5], [19.6, 2.5], [19.6, 3.5], [19.0, 3.5]]
  - material: grass     # a lawn island in the plaza
    polygon: [[17.0, 4.5], [20.0, 4.8], [19.5, 7.0], [16.8, 6.8]]
  - material: concrete  # a path leaving the plaza across the lawn
    polygon: [[22.0, 5.0], [40.0, 20.0], [39.0, 21.5], [21.0, 6.5]]
  - material: sand
    polygon: [[26.0, 12.0], [31.0, 12.5], [30.0, 17.0], [25.0, 15.0]]

obstacles:
  - {shape: box, material: concrete, center_m: [15.0, -2.2], size_m: [2.0, 0.5, 0.45]}
  - {shape: cylinder, material: metal, center_m: [21.5, 1.0], radius_m: 0.3, height_m: 0.9}   # a bin
  - {shape: cylinder, material: grass, center_m: [8.0, 2.3], radius_m: 0.5, height_m: 0.8}    # a hedge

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
  period_s: 2.09   # one cloud per sweep (half a period): 67 clouds in 70 s, as the paper's Outdoor2
  profile: triangle

robot:
  start_m: [0.0, 0.0]
  heading_rad: 0.0
  speed_mps: 0.75
  yaw_rate_radps: 0.012    # a 62 m radius curve to the left
  bobbing: {amplitude_m: 0.012, frequency_hz: 1.8, pitch_amplitude_rad: 0.015}

lighting:
  sun_azimuth_rad: 0.6
  sun_elevation_rad: 0.8
  sun_intensity: 0.9
  ambient: 0.40
  cloud_period_s: 20.0
  cloud_depth: 0.7
  shade:
    - strength: 0.7
      polygon: [[4.0, -3.0], [7.0, -2.0], [7.5, 0.5], [5.0, 1.5], [3.5, -0.5]]
    - strength: 0.8
      polygon: [[24.0, 6.0], [30.0, 8.0], [31.0, 14.0], [25.0, 13.0]]
