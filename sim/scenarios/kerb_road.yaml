# kerb_road (issue 14): crossing a street. The robot walks along +x at 0.5 m/s off a concrete
# pavement, down a 12 cm kerb onto the road, over a traffic island (8 cm up, 8 cm down), and
# up a 15 cm kerb onto the far pavement, which sits 3 cm higher than the near one. A grass
# verge and a drain grate give the terrain classifier something besides concrete. Heights are
# offsets over the base ground (docs/simulation.md, relief): near pavement 0, road -0.12,
# island -0.04, far pavement +0.03.
name: kerb_road
seed: 141

ground:
  default_material: concrete
  edge_roughness_m: 0.01
  waves:                        # a worn surface: millimetres over metres
    - {amplitude_m: 0.003, wavelength_m: 3.7, direction_rad: 0.4}
    - {amplitude_m: 0.001, wavelength_m: 0.7, direction_rad: 2.0, phase_rad: 0.9}

patches:
  - material: grass     # the verge along the near pavement, left of the robot
    polygon: [[-5.0, 1.2], [6.0, 1.2], [6.0, 4.0], [-5.0, 4.0]]
  - material: grass     # and along the far one, right of the robot
    polygon: [[13.3, -4.0], [30.0, -4.0], [30.0, -1.3], [13.3, -1.3]]
  - material: metal     # a drain grate in the gutter, in the path just past the kerb
    polygon: [[6.0, -0.3], [6.5, -0.3], [6.5, 0.3], [6.0, 0.3]]

relief:
  - kind: lowered       # the road: 7 m wide, 12 cm below the near pavement
    depth_m: 0.12
    polygon: [[6.0, -20.0], [13.0, -20.0], [13.0, 20.0], [6.0, 20.0]]
  - kind: lowered       # a traffic island, 8 cm above the road (offset -0.04)
    depth_m: 0.04
    material: concrete
    polygon: [[9.2, -3.0], [10.4, -3.0], [10.4, 3.0], [9.2, 3.0]]
  - kind: raised        # the far pavement: 3 cm above the near one, 15 cm above the road
    height_m: 0.03
    polygon: [[13.0, -20.0], [30.0, -20.0], [30.0, 20.0], [13.0, 20.0]]

obstacles:
  - {shape: cylinder, material: metal, center_m: [5.6, -1.4], radius_m: 0.05, height_m: 1.2}   # a bollard
  - {shape: box, material: concrete, center_m: [15.5, 1.6], size_m: [0.6, 0.6, 0.5]}          # a planter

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
  period_s: 2.0    # a full nod every 2 s: at 0.5 m/s the ground ahead is swept every metre
  profile: triangle

robot:
  start_m: [0.0, 0.0]
  heading_rad: 0.0
  speed_mps: 0.5          # a careful walk: 25 m in 50 s
  bobbing: {amplitude_m: 0.010, frequency_hz: 1.6, pitch_amplitude_rad: 0.012}

lighting:
  sun_azimuth_rad: 2.4
  sun_elevation_rad: 0.7
  sun_intensity: 0.85
  ambient: 0.40
  shade:
    - strength: 0.7     # a building's shadow over the near pavement
      polygon: [[-5.0, -4.0], [3.0, -4.0], [3.0, -1.0], [-5.0, -1.0]]
