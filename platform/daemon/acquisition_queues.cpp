#include "footing/daemon/acquisition_queues.hpp"

namespace footing::daemon {

AcquisitionQueues::AcquisitionQueues(const platform::DaemonConfig& config, std::size_t laser_steps)
    : scans(static_cast<std::size_t>(config.queues.scans),
            [laser_steps](std::size_t) {
              LaserScan s;
              s.steps.reserve(laser_steps);
              return s;
            }),
      frames(static_cast<std::size_t>(config.queues.frames), [&config](std::size_t) {
        CameraFrame f;
        f.image.resize(config.camera.width, config.camera.height);
        f.segments.width = config.camera.width;
        f.segments.height = config.camera.height;
        f.segments.label.assign(
            static_cast<std::size_t>(config.camera.width) * static_cast<std::size_t>(config.camera.height),
            0U);
        return f;
      }) {}

}  // namespace footing::daemon
