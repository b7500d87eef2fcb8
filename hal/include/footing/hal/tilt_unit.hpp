// The tilt unit: a servo nodding the laser between two angles, with an index switch at
// one end. It answers "what was the tilt angle at time t?" for any recent t.
#pragma once

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"

namespace footing::hal {

class TiltUnit {
 public:
  virtual ~TiltUnit() = default;
  // Starts the motion (commands the servo). May block up to its timeout.
  virtual Status start() = 0;
  // Tilt angle in rad (positive pitches the scan plane down towards the ground) at t_ns.
  // Error::stale when t_ns is before the retained history; Error::not_connected before
  // the first index event has anchored the profile.
  [[nodiscard]] virtual Result<float> angle_at(Nanoseconds t_ns) const = 0;
  // Feeds pending index events into the model; call from the loop. Never blocks.
  virtual Status poll() = 0;
  virtual void stop() = 0;
};

}  // namespace footing::hal
