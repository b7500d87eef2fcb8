# park_ditch (issue 14): a park path. The robot walks along +x at 0.5 m/s on a 1.5 m concrete
# path through grass. A drainage ditch (0.6 m wide, 0.3 m deep: a gap) crosses the park at
# x = 8; the path crosses it on a metal footbridge 2 cm proud of the path, so the ditch is a gap
# on both sides of the robot's way. Rocks lie in the grass either side (one too tall for the
# high-step gait, the others climbable), a hole 0.25 m deep sits beside the path, a sand
# track, and a narrow gully (0.2 m wide: stepped across, rough, not a gap).
name: park_ditch
seed: 142

ground:
  default_material: grass
  edge_roughness_m: 0.03
  waves:
    - {amplitude_m: 0.012, wavelength_m: 4.3, direction_rad: 0.8}
    - {amplitude_m: 0.004, wavelength_m: 1.1, direction_rad: 2.1, phase_rad: 0.3}

patches:
  - material: concrete  # the path
    polygon: [[-5.0, -0.75], [30.0, -0.75], [30.0, 0.75], [-5.0, 0.75]]
  - material: sand      # a sand track joining the path from the right
    polygon: [[15.0, -6.0], [17.0, -6.0], [17.0, -0.75], [15.0, -0.75]]

relief:
  - kind: ditch         # the drainage ditch across the park (relief paints over the path)
    depth_m: 0.30
    material: grass
    polygon: [[7.7, -15.0], [8.3, -15.0], [8.3, 15.0], [7.7, 15.0]]
  - kind: raised        # the footbridge over it, 2 cm above the path, 1.2 m wide
    height_m: 0.02
    material: metal
    polygon: [[7.4, -0.6], [8.6, -0.6], [8.6, 0.6], [7.4, 0.6]]
  - kind: hole          # a hole in the lawn left of the path
    depth_m: 0.25
    polygon: [[12.0, 1.0], [12.45, 1.0], [12.45, 1.45], [12.0, 1.45]]
  - kind: ditch         # a narrow gully right of the path: deep but only 0.2 m wide
    depth_m: 0.20
    polygon: [[19.0, -3.5], [19.2, -3.5], [19.2, -0.9], [19.0, -0.9]]

obstacles:
  # Rocks: half ellipsoids on the grass, size_m = length, width, height.
  - {shape: rock, material: concrete, center_m: [4.5, 1.4], size_m: [0.35, 0.25, 0.10], yaw_rad: 0.3}
  - {shape: rock, material: concrete, center_m: [10.5, -1.5], size_m: [0.7, 0.5, 0.30], yaw_rad: -0.5}
  - {shape: rock, material: concrete, center_m: [14.0, 1.3], size_m: [0.3, 0.3, 0.14]}
  - {shape: rock, material: metal, center_m: [21.0, -1.3], size_m: [0.4, 0.3, 0.12], yaw_rad: 1.1}   # a rusty boulder marker
  - {shape: cylinder, material: grass, center_m: [17.5, 2.5], radius_m: 0.6, height_m: 0.9}   # a bush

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
  bobbing: {amplitude_m: 0.012, frequency_hz: 1.6, pitch_amplitude_rad: 0.015}

lighting:
  sun_azimuth_rad: 0.9
  sun_elevation_rad: 0.8
  sun_intensity: 0.9
  ambient: 0.40
  cloud_period_s: 25.0
  cloud_depth: 0.5
  shade:
    - strength: 0.7     # a tree's shadow across the path
      polygon: [[5.0, -2.0], [6.5, -2.0], [6.8, 1.5], [5.2, 1.8]]
