# wet_path: outdoor1's campus walk half an hour after a shower (issue 20: materials whose
# returns overlap as real ones do). Same layout as outdoor1 (path, sand pit, manhole
# cover, steel plate), but the concrete is wet, the sand is wet and the steel is rusted;
# the grass is left as it is (wet blades: not modelled). Run by path:
#   footing-bench --scenario bench/hil/scenes/wet_path.yaml ...
# The laser parameters below are ours, physically motivated (docs/simulation.md, "Scenes
# with overlapping materials"); nothing here was tuned against a bench figure.
name: wet_path
seed: 111

ground:
  default_material: grass
  base_height_m: 0.0
  slope: [0.0, 0.0]
  edge_roughness_m: 0.03
  waves:
    - {amplitude_m: 0.015, wavelength_m: 3.7, direction_rad: 0.3, phase_rad: 0.0}
    - {amplitude_m: 0.008, wavelength_m: 1.9, direction_rad: 1.9, phase_rad: 1.2}

patches:
  # The path, 1.6 m wide, bending left after 16 m.
  - material: concrete
    polygon: [[-3.0, -0.8], [16.0, -0.8], [22.0, 0.4], [36.0, 0.4], [36.0, 2.0], [22.0, 2.0], [16.0, 0.8], [-3.0, 0.8]]
  - material: sand
    polygon: [[8.0, -0.3], [9.5, -0.6], [12.5, -0.5], [13.0, -3.5], [8.5, -3.2]]
  - material: sand
    polygon: [[27.0, 0.8], [31.0, 0.7], [31.5, 2.0], [27.5, 2.2]]
  - material: metal   # manhole cover, 0.66 m across
    polygon: [[3.530, 0.250], [3.505, 0.376], [3.433, 0.483], [3.326, 0.555], [3.200, 0.580], [3.074, 0.555], [2.967, 0.483], [2.895, 0.376], [2.870, 0.250], [2.895, 0.124], [2.967, 0.017], [3.074, -0.055], [3.200, -0.080], [3.326, -0.055], [3.433, 0.017], [3.505, 0.124]]
  - material: metal   # a steel plate over a trench
    polygon: [[18.0, -0.3], [19.2, -0.1], [19.0, 1.2], [17.8, 1.0]]
  - material: metal
    polygon: [[24.330, 0.500], [24.305, 0.626], [24.233, 0.733], [24.126, 0.805], [24.000, 0.830], [23.874, 0.805], [23.767, 0.733], [23.695, 0.626], [23.670, 0.500], [23.695, 0.374], [23.767, 0.267], [23.874, 0.195], [24.000, 0.170], [24.126, 0.195], [24.233, 0.267], [24.305, 0.374]]

obstacles:
  - {shape: cylinder, material: metal, center_m: [6.0, 1.3], radius_m: 0.04, height_m: 1.0}     # a bollard
  - {shape: box, material: concrete, center_m: [12.0, 1.6], size_m: [1.6, 0.4, 0.45], yaw_rad: 0.1}  # a bench base
  - {shape: cylinder, material: grass, center_m: [21.0, -1.6], radius_m: 0.35, height_m: 0.6}   # a shrub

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
  period_s: 2.14   # one cloud per sweep (half a period): 42 clouds in 45 s, as the paper's Outdoor1
  profile: triangle

robot:
  start_m: [0.0, 0.0]
  heading_rad: 0.0
  speed_mps: 0.75
  bobbing: {amplitude_m: 0.012, frequency_hz: 1.8, pitch_amplitude_rad: 0.015}

lighting:
  sun_azimuth_rad: 2.4
  sun_elevation_rad: 0.75
  sun_intensity: 0.85
  ambient: 0.40
  exposure: 1.0
  shade:
    - strength: 0.75   # a tree's shadow across the path
      polygon: [[2.5, -2.5], [4.2, -2.2], [5.0, 0.2], [4.6, 1.8], [3.2, 2.3], [2.3, 0.9]]
    - strength: 0.7
      polygon: [[14.0, -1.5], [17.0, -1.2], [17.5, 2.5], [14.5, 2.5]]

laser:
  materials:
    concrete:            # wet: a water film darkens it and adds a glossy (specular) part
      intensity_at_1m: 1500
      incidence_weight: 0.85
      incidence_exponent: 1.5
      noise: normal
      noise_cv: 0.22     # patchy: dry and wet spots, a puddle's film
    sand:                # wet: water in the pores darkens it, it stays granular (diffuse)
      intensity_at_1m: 1800
      incidence_weight: 0.65
      incidence_exponent: 1.0
      noise: lognormal
      noise_cv: 0.22
    metal:               # rusted steel: iron oxide is matte and darker than bare cast iron
      intensity_at_1m: 2400
      incidence_weight: 0.75
      incidence_exponent: 1.0
      noise: weibull
      noise_cv: 0.30
