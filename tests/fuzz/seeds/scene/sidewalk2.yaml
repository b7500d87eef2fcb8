# Sidewalk2 (after the paper's Sidewalk2: 60 s, 20 clouds, standing; its figure shows a
# manhole cover in the sidewalk). Concrete sidewalk with a cast-iron manhole cover ahead,
# a sand strip (a playground's edge) on the right, grass on the left.
name: sidewalk2
seed: 12

ground:
  default_material: grass
  edge_roughness_m: 0.025
  waves:
    - {amplitude_m: 0.012, wavelength_m: 3.3, direction_rad: 0.2}
    - {amplitude_m: 0.005, wavelength_m: 1.1, direction_rad: 1.7, phase_rad: 2.0}

patches:
  - material: sand
    polygon: [[-5.0, -3.5], [20.0, -3.5], [20.0, -0.85], [-5.0, -0.9]]
  - material: concrete
    polygon: [[-5.0, -0.8], [20.0, -0.8], [20.0, 0.8], [-5.0, 0.8]]
  - material: metal    # manhole cover, 0.66 m across, 1.7 m ahead
    polygon: [[2.130, 0.050], [2.114, 0.152], [2.067, 0.244], [1.994, 0.317], [1.902, 0.364], [1.800, 0.380], [1.698, 0.364], [1.606, 0.317], [1.533, 0.244], [1.486, 0.152], [1.470, 0.050], [1.486, -0.052], [1.533, -0.144], [1.606, -0.217], [1.698, -0.264], [1.800, -0.280], [1.902, -0.264], [1.994, -0.217], [2.067, -0.144], [2.114, -0.052]]

obstacles:
  - {shape: box, material: concrete, center_m: [4.2, -1.4], size_m: [0.5, 0.5, 0.4], yaw_rad: 0.3}  # a planter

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
  period_s: 6.0    # one cloud per sweep (half a period): 20 clouds in 60 s, as the paper's Sidewalk2
  profile: triangle

robot:
  start_m: [0.0, 0.0]
  heading_rad: -0.15
  speed_mps: 0.0

lighting:
  sun_azimuth_rad: -2.2
  sun_elevation_rad: 1.0
  sun_intensity: 0.9
  ambient: 0.40
  shade:
    - strength: 0.75   # a building's shadow over the left verge
      polygon: [[-5.0, 0.6], [20.0, 1.3], [20.0, 6.0], [-5.0, 6.0]]
