# footingd on the simulated HAL: no hardware needed. `footingd --check-config` this file,
# then `footingd --config sim.yaml`. docs/configuration.md describes every key.
laser:
  backend: sim
  first_step: 0
  last_step: 1080
  command: ME

tilt:
  backend: sim
  min_angle_deg: -10
  max_angle_deg: 40
  period_s: 2.0

camera:
  backend: sim
  width: 640
  height: 480
  fps: 4                    # the simulated camera renders each frame (~0.2 s here)
  pixel_format: yuyv
  calibration_file: camera_info_640x480.yaml

can:
  backend: sim
  base_id: 0x120
  heartbeat_hz: 10
  terrain_hz: 20

perception:
  segmenter: felzenszwalb
  classifier: likelihood
  felzenszwalb: {sigma: 0.8, k: 300, min_size: 50}

health:
  camera_timeout_ms: 1500    # rendering is slow on a loaded desk machine; a real camera keeps 500

logging:
  level: info
  sink: stderr

# The simulated world the sim backends see (docs/configuration.md, "sim").
sim:
  scene: outdoor1            # a bench scenario (bench/scenarios) or a scene file
  seed: 1
  training_per_material: 60000   # no perception.model_file: trained from the scene at start
  camera_source: render
