// The device factory's simulated family in a footingd built without the simulator
// (FOOTING_WITH_SIM=OFF, e.g. a robot image): every `sim` laser or camera backend is
// refused at start-up with a message that says why.
#include "footing/daemon/sim_devices.hpp"

namespace footing::daemon {

bool sim_devices_built_in() noexcept {
  return false;
}

Detailed<std::unique_ptr<SimDevices>> make_sim_devices(const platform::DaemonConfig& /*config*/,
                                                       Nanoseconds /*now_ns*/) {
  return fail(
      Error::unsupported,
      "backend: sim needs the simulator, and this footingd was built without it (FOOTING_WITH_SIM=OFF); "
      "use the linux backends or a build with the simulator");
}

}  // namespace footing::daemon
