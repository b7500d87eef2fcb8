// hal::CanBus on a Linux SocketCAN raw socket (can0, vcan0, slcan0, ...).
//
// Lifecycle: construct with a configuration -> open() (creates and binds the socket,
// installs filters; allocates nothing afterwards) -> send()/receive() from the loop ->
// close() or destruction. send() and receive() never allocate and never throw.
// Thread safety: one thread calls send(), one thread calls receive() (they may differ);
// counters(), state() and fd_enabled() may be called from any thread. open() and close()
// must not run concurrently with send() or receive(). The socket is never replaced
// while open: after an interface removal, receive() re-binds the same socket.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>
#include <vector>

#include "footing/core/counters.hpp"
#include "footing/hal/can_bus.hpp"
#include "footing/hal/socketcan/can_error_state.hpp"

namespace footing::hal {

// One kernel receive filter: a frame passes when (frame_id & mask) == (id & mask).
// extended selects 29-bit ids (the EFF flag takes part in the match, so an 11-bit filter
// never passes 29-bit frames and vice versa). invert passes what does not match.
struct CanFilterSpec {
  std::uint32_t id = 0;
  std::uint32_t mask = 0;
  bool extended = false;
  bool invert = false;
};

struct SocketCanConfig {
  std::string interface;                 // interface name, at most 15 characters
  std::vector<CanFilterSpec> filters;    // empty: every data frame passes
  bool receive_error_frames = true;      // deliver controller error frames (error_frame = true)
  bool enable_fd = false;                // accept and send CAN FD frames if the interface's MTU allows
  bool receive_own_frames = false;       // CAN_RAW_RECV_OWN_MSGS (tests)
  int receive_buffer_bytes = 0;          // SO_RCVBUF; 0 keeps the kernel default
  // Bounded retry for a full queue (EAGAIN: socket send buffer; ENOBUFS: the interface's
  // queue): send() waits at most send_retries * send_retry_wait_ns, then drops the frame.
  int send_retries = 3;
  Nanoseconds send_retry_wait_ns = 200 * kNsPerUs;
  // When the interface is removed (USB adapter unplugged, vcan deleted), send() and
  // receive() report not_connected, and receive() binds the socket again to the
  // interface of that name, at most once per backoff (doubling from min to max).
  Nanoseconds rebind_backoff_min_ns = 100 * kNsPerMs;
  Nanoseconds rebind_backoff_max_ns = 2 * kNsPerS;
};

class SocketCanBus final : public CanBus {
 public:
  explicit SocketCanBus(SocketCanConfig config);
  ~SocketCanBus() override;
  SocketCanBus(const SocketCanBus&) = delete;
  SocketCanBus& operator=(const SocketCanBus&) = delete;

  // Creates the socket and binds it to the interface. Errors: invalid_argument (name too
  // long, more filters than the kernel accepts), not_connected (no such interface),
  // io_error (socket or setsockopt refused; also where the kernel has no CAN support).
  // enable_fd on an interface without the FD MTU is not an error: fd_enabled() is false.
  Status open() override;
  void close() noexcept;

  // Queues one frame. ok: queued. Error::capacity_exceeded: the queue stayed full through
  // the bounded retry and the frame was dropped (tx_dropped). Error::unsupported: FD frame
  // without FD, or len out of range. Error::not_connected: interface down or gone.
  // Error::io_error: any other refusal. Never blocks longer than the bounded retry.
  Status send(const CanFrame& frame) override;

  // Waits at most timeout_ns (0: does not wait). true: `out` holds a frame (data or error
  // frame) with its kernel receive stamp on the monotonic clock; false: nothing arrived.
  // Error::not_connected: interface down or gone (while gone, each call may wait up to
  // timeout_ns for the next re-open attempt); Error::io_error otherwise.
  // Frames the kernel dropped because this socket's queue was full are counted in
  // rx_overflow when the next frame after them is read (SO_RXQ_OVFL rides on it).
  Result<bool> receive(CanFrame& out, Nanoseconds timeout_ns) override;

  [[nodiscard]] CanBusState state() const override { return state_.load(std::memory_order_relaxed); }
  [[nodiscard]] CanCounters counters() const override;
  [[nodiscard]] bool fd_enabled() const noexcept { return fd_enabled_; }
  // Receive and send failures that were neither "nothing there", a full queue, nor the
  // interface being down or removed.
  [[nodiscard]] std::uint64_t io_errors() const noexcept { return io_errors_.value(); }
  // Times the interface was removed under us, and times the socket was bound to it
  // again afterwards.
  [[nodiscard]] std::uint64_t vanished() const noexcept { return vanished_.value(); }
  [[nodiscard]] std::uint64_t rebinds() const noexcept { return rebinds_.value(); }
  [[nodiscard]] int native_handle() const noexcept { return fd_; }
  [[nodiscard]] const std::string& interface() const noexcept { return config_.interface; }

 private:
  SocketCanConfig config_;
  int fd_ = -1;
  bool fd_enabled_ = false;
  std::uint32_t kernel_drops_seen_ = 0;  // last SO_RXQ_OVFL value
  std::atomic<bool> lost_{false};        // the interface was removed; receive() re-binds
  Nanoseconds next_rebind_ns_ = 0;       // receive thread only
  Nanoseconds backoff_ns_ = 0;           // receive thread only; 0: no attempt yet
  void lose_interface() noexcept;
  [[nodiscard]] bool apply_filters(int fd) const noexcept;
  Status try_rebind(Nanoseconds wait_ns) noexcept;
  CanErrorTracker tracker_;
  std::atomic<CanBusState> state_{CanBusState::error_active};
  Counter tx_ok_, tx_dropped_, tx_retries_, rx_ok_, rx_overflow_, error_frames_, bus_off_,
      recoveries_, io_errors_, vanished_, rebinds_;
};

}  // namespace footing::hal
