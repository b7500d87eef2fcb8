// Serves a SimScipSensor on a pseudo-terminal (the device a USB Hokuyo would be) or a
// TCP port on loopback (an -EW model), from its own thread, pacing scans by the host's
// monotonic clock. A disconnect_mid_scan fault makes it drop the link: the pty is torn
// down and a new one appears under the same path (like USB re-enumeration); the TCP
// client is closed and the next one accepted.
#pragma once

#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "footing/core/error.hpp"
#include "footing/hal/sim/sim_scip_sensor.hpp"

namespace footing::hal::sim {

class SimScipServer {
 public:
  // Creates a pty and a symlink `link_path` to its slave device. The sensor must outlive
  // the server.
  static Result<std::unique_ptr<SimScipServer>> serve_pty(SimScipSensor& sensor, std::string link_path);
  // Listens on 127.0.0.1:`port` (0: any free port; see port()).
  static Result<std::unique_ptr<SimScipServer>> serve_tcp(SimScipSensor& sensor, std::uint16_t port);

  ~SimScipServer();
  SimScipServer(const SimScipServer&) = delete;
  SimScipServer& operator=(const SimScipServer&) = delete;

  void stop();
  [[nodiscard]] const std::string& device_path() const noexcept { return link_path_; }
  [[nodiscard]] std::uint16_t port() const noexcept { return port_; }
  [[nodiscard]] std::uint64_t disconnects() const noexcept { return disconnects_.load(); }

  // Runs f(sensor) under the server's lock (inject faults, read what was sent).
  template <typename F>
  auto with_sensor(F&& f) {
    std::lock_guard lock(mutex_);
    return f(sensor_);
  }

 private:
  explicit SimScipServer(SimScipSensor& sensor) : sensor_(sensor) {}
  Status open_pty();
  void close_pty();
  void run_pty();
  void run_tcp();
  // Moves bytes between `fd` and the sensor until the link drops or stop(). false when
  // the sensor asked for a disconnect.
  bool pump(int fd);
  [[nodiscard]] std::int64_t elapsed_ms() const;

  SimScipSensor& sensor_;
  std::mutex mutex_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> disconnects_{0};
  std::string link_path_;
  int master_fd_ = -1;
  int slave_keep_fd_ = -1;  // keeps the pty alive (no POLLHUP spin) between clients
  int listen_fd_ = -1;
  std::uint16_t port_ = 0;
  std::int64_t start_ns_ = 0;
};

}  // namespace footing::hal::sim
