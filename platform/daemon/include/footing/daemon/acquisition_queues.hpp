// The queues between the sources of sensor data and footingd's loop. Live, each
// acquisition thread (laser, camera) is the one producer of its queue; in a replay the
// ReplaySource fills the same queues from the recording, on the loop's thread. The loop
// is the one consumer: every scan in order, the newest frame. Both pools are built once,
// at start-up, at the configured sizes (queues.*, camera.width/height); nothing
// allocates afterwards.
#pragma once

#include <cstddef>

#include "footing/core/image.hpp"
#include "footing/core/laser_scan.hpp"
#include "footing/platform/config.hpp"
#include "footing/platform/queue.hpp"
#include "footing/segmentation/felzenszwalb.hpp"

namespace footing::daemon {

// A camera frame in its queue slot, with its Felzenszwalb segments when the camera
// thread made them (camera-guided segmentation), so the loop never waits for them.
// A replay hands frames on unsegmented: the pipeline segments them in the loop.
struct CameraFrame {
  ImageRgb8 image;
  segmentation::SegmentLabels segments;
  bool segmented = false;
};

struct AcquisitionQueues {
  // Slots from config.queues; scans reserve `laser_steps` steps, frames are
  // config.camera's size (a frame of another size is refused by whoever fills the slot).
  AcquisitionQueues(const platform::DaemonConfig& config, std::size_t laser_steps);

  platform::SpscPool<LaserScan> scans;
  platform::SpscPool<CameraFrame> frames;
};

}  // namespace footing::daemon
