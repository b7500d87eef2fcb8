# footingd on the robot (installed as /etc/footing/robot.yaml; the systemd unit starts
# `footingd --config /etc/footing/robot.yaml`). docs/configuration.md describes every key.
laser:
  backend: linux
  device: /dev/hokuyo            # udev rule 60-footing-hokuyo.rules makes this symlink
  first_step: 180                # the ground ahead: +-90 degrees around straight ahead
  last_step: 900
  cluster: 1
  command: ME                    # range + intensity (the classifier needs intensity)

tilt:
  backend: linux
  pwm_chip: 0
  pwm_channel: 0
  min_angle_deg: -10
  max_angle_deg: 40
  period_s: 2.0
  gpio_chip: gpiochip0
  index_line: 17

camera:
  backend: linux
  device: /dev/video0
  width: 640
  height: 480
  fps: 30
  pixel_format: mjpeg
  exposure: auto
  white_balance: auto
  calibration_file: camera_info_640x480.yaml

can:
  backend: linux
  interface: can0
  base_id: 0x120
  heartbeat_hz: 10
  terrain_hz: 20

perception:
  segmenter: felzenszwalb
  classifier: likelihood
  # model_file: terrain.model    # required to run on the robot: footing-train's output
  #                              # (docs/intensity-model.md); footingd refuses to start without it
  felzenszwalb: {sigma: 0.8, k: 300, min_size: 50}

realtime:
  enabled: true
  lock_memory: true
  threads:
    laser: {priority: 80, cpu: 1}
    camera: {priority: 60, cpu: 1}
    pipeline: {priority: 50, cpu: 0}
    can: {priority: 70, cpu: 0}

logging:
  level: info
  sink: journal
  rate_limit_per_s: 5
  burst: 10

health:
  laser_timeout_ms: 500
  camera_timeout_ms: 500

record:
  max_bytes: 4294967296          # 4 GiB for the whole recording directory
  segment_bytes: 67108864        # 64 MiB per segment file

mount:                           # measured on the robot (robot frame: x forward, z up, metres)
  tilt_axis_m: [0.10, 0.0, 0.38]
  laser_offset_m: [0.0, 0.0, 0.0]
  camera_position_m: [0.12, 0.0, 0.45]
  camera_rpy_deg: [0.0, 35.0, 0.0]  # pitch 35 degrees down
