# Sidewalk1 (after the paper's Sidewalk1: 79 s, 23 clouds, the cart standing still).
# A concrete sidewalk, 1.5 m wide, with grass on both sides; the robot stands on it
# looking a little to the left, so both verges are in view. A street lamp's shadow.
name: sidewalk1
seed: 11

ground:
  default_material: grass
  slope: [0.0, 0.01]          # 1 % camber toward the kerb
  edge_roughness_m: 0.02
  waves:
    - {amplitude_m: 0.010, wavelength_m: 2.9, direction_rad: 0.7}
    - {amplitude_m: 0.004, wavelength_m: 0.9, direction_rad: 2.3, phase_rad: 0.5}

patches:
  - material: concrete
    polygon: [[-5.0, -0.75], [20.0, -0.75], [20.0, 0.75], [-5.0, 0.75]]

obstacles:
  - {shape: cylinder, material: metal, center_m: [3.5, 1.1], radius_m: 0.06, height_m: 3.0}   # lamp post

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
  period_s: 6.87   # one cloud per sweep (half a period): 23 clouds in 79 s, as the paper's Sidewalk1
  profile: triangle

robot:
  start_m: [0.0, -0.2]
  heading_rad: 0.20
  speed_mps: 0.0
  bobbing: {amplitude_m: 0.0, frequency_hz: 0.0}

lighting:
  sun_azimuth_rad: 2.0
  sun_elevation_rad: 0.9
  sun_intensity: 0.85
  ambient: 0.40
  shade:
    - strength: 0.7
      polygon: [[2.4, -1.5], [3.2, -1.5], [3.6, 1.2], [3.4, 1.2]]
