# step_ramp (issue 14): a plaza with a stair step and a ramp. The robot walks along +x at
# 0.5 m/s on concrete, up a 14 cm stair step onto a terrace (climbable by the high-step gait),
# across it, and down a 3 m ramp (14 cm over 3 m, 2.7 degrees: free) back to the plaza;
# beside the step a second one of 20 cm (too high: an obstacle) and a steep side ramp
# (14 cm over 0.4 m, 19 degrees: rough). Grass beds either side.
name: step_ramp
seed: 143

ground:
  default_material: concrete
  edge_roughness_m: 0.01
  waves:
    - {amplitude_m: 0.002, wavelength_m: 3.1, direction_rad: 0.2}

patches:
  - material: grass
    polygon: [[-5.0, 2.0], [25.0, 2.0], [25.0, 5.0], [-5.0, 5.0]]
  - material: grass
    polygon: [[-5.0, -5.0], [25.0, -5.0], [25.0, -2.0], [-5.0, -2.0]]

relief:
  - kind: raised        # the terrace: a 14 cm step up at x = 5
    height_m: 0.14
    polygon: [[5.0, -1.5], [11.0, -1.5], [11.0, 1.5], [5.0, 1.5]]
  - kind: ramp          # down from the terrace to the plaza over 3 m
    from_m: [11.0, 0.0]
    to_m: [14.0, 0.0]
    from_height_m: 0.14
    to_height_m: 0.0
    polygon: [[11.0, -1.5], [14.0, -1.5], [14.0, 1.5], [11.0, 1.5]]
  - kind: raised        # a higher block left of the terrace: 20 cm, beyond the high step
    height_m: 0.20
    polygon: [[6.0, 1.5], [9.0, 1.5], [9.0, 2.5], [6.0, 2.5]]
  - kind: ramp          # a steep wheel ramp right of the terrace
    from_m: [7.0, -1.9]
    to_m: [7.0, -1.5]
    from_height_m: 0.0
    to_height_m: 0.14
    polygon: [[6.5, -1.9], [7.5, -1.9], [7.5, -1.5], [6.5, -1.5]]

obstacles:
  - {shape: box, material: metal, center_m: [16.5, -1.2], size_m: [0.5, 0.5, 0.9]}   # a ticket machine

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
  speed_mps: 0.5
  bobbing: {amplitude_m: 0.010, frequency_hz: 1.6, pitch_amplitude_rad: 0.012}

lighting:
  sun_azimuth_rad: 1.9
  sun_elevation_rad: 0.9
  sun_intensity: 0.85
  ambient: 0.42
