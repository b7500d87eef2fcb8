// A byte stream to the sensor. The SCIP code does not know whether it is USB serial
// (CDC-ACM, /dev/ttyACM*) or TCP (the -EW models): both are file descriptors polled with
// timeouts. Not thread-safe; one owner.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "footing/core/clock.hpp"
#include "footing/core/error.hpp"

namespace footing::hal::hokuyo {

class ByteTransport {
 public:
  virtual ~ByteTransport() = default;
  // Opens (or reopens) the link; may block up to timeout_ns. io_error / timeout /
  // not_connected when the device is absent.
  virtual Status open(Nanoseconds timeout_ns) = 0;
  virtual void close() noexcept = 0;
  // Waits at most timeout_ns. Returns the number of bytes read, 0 when none arrived.
  // Error::not_connected on EOF, POLLERR/POLLHUP or a vanished device. Never allocates.
  virtual Result<std::size_t> read(std::span<std::uint8_t> buffer, Nanoseconds timeout_ns) = 0;
  // Writes all bytes within timeout_ns (Error::timeout otherwise).
  virtual Status write(std::span<const std::uint8_t> bytes, Nanoseconds timeout_ns) = 0;
  [[nodiscard]] virtual bool is_open() const noexcept = 0;
  // "serial:/dev/ttyACM0", "tcp:192.168.0.10:10940", for messages.
  [[nodiscard]] virtual std::string describe() const = 0;
};

// Shared poll()-based read/write over a non-blocking file descriptor.
class FdTransport : public ByteTransport {
 public:
  ~FdTransport() override;
  void close() noexcept override;
  Result<std::size_t> read(std::span<std::uint8_t> buffer, Nanoseconds timeout_ns) override;
  Status write(std::span<const std::uint8_t> bytes, Nanoseconds timeout_ns) override;
  [[nodiscard]] bool is_open() const noexcept override { return fd_ >= 0; }

 protected:
  int fd_ = -1;
};

// USB CDC-ACM serial port in raw mode. The baud rate does not matter for USB.
class SerialTransport final : public FdTransport {
 public:
  explicit SerialTransport(std::string path) : path_(std::move(path)) {}
  Status open(Nanoseconds timeout_ns) override;
  [[nodiscard]] std::string describe() const override { return "serial:" + path_; }

 private:
  std::string path_;
};

// TCP client (UTM-30LX-EW default 192.168.0.10:10940), TCP_NODELAY.
class TcpTransport final : public FdTransport {
 public:
  static constexpr std::uint16_t kDefaultPort = 10940;
  TcpTransport(std::string host, std::uint16_t port) : host_(std::move(host)), port_(port) {}
  Status open(Nanoseconds timeout_ns) override;
  [[nodiscard]] std::string describe() const override {
    return "tcp:" + host_ + ":" + std::to_string(port_);
  }

 private:
  std::string host_;
  std::uint16_t port_;
};

}  // namespace footing::hal::hokuyo
