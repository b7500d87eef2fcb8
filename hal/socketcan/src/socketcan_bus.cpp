#include "footing/hal/socketcan/socketcan_bus.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <cstring>
#include <utility>

namespace footing::hal {

namespace {

constexpr Nanoseconds timespec_ns(const timespec& ts) noexcept {
  return static_cast<Nanoseconds>(ts.tv_sec) * kNsPerS + static_cast<Nanoseconds>(ts.tv_nsec);
}

timespec ns_timespec(Nanoseconds ns) noexcept {
  if (ns < 0) ns = 0;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(ns % kNsPerS);
  return ts;
}

Nanoseconds read_clock(clockid_t id) noexcept {
  timespec ts{};
  clock_gettime(id, &ts);
  return timespec_ns(ts);
}

bool is_gone(int err) noexcept { return err == ENETDOWN || err == ENODEV || err == ENXIO; }

// The interface itself was removed (ENETDOWN only means "down": the binding survives).
bool is_removed(int err) noexcept { return err == ENODEV || err == ENXIO; }

}  // namespace

bool SocketCanBus::apply_filters(int fd) const noexcept {
  // An empty list is the kernel's own default, one filter that passes everything. It is
  // set explicitly because the kernel drops a socket's filters when its interface is
  // unregistered, and a re-bound socket without filters would receive nothing.
  can_filter filters[512];
  std::size_t n = 0;
  for (const CanFilterSpec& f : config_.filters) {
    const canid_t eff = f.extended ? CAN_EFF_FLAG : 0U;
    filters[n].can_id = (f.id & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK)) | eff;
    filters[n].can_mask = (f.mask & (f.extended ? CAN_EFF_MASK : CAN_SFF_MASK)) | CAN_EFF_FLAG | CAN_RTR_FLAG;
    if (f.invert) filters[n].can_id |= CAN_INV_FILTER;
    ++n;
  }
  if (n == 0) {
    filters[0].can_id = 0;
    filters[0].can_mask = 0;
    n = 1;
  }
  return ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, filters, static_cast<socklen_t>(n * sizeof(can_filter))) == 0;
}

SocketCanBus::SocketCanBus(SocketCanConfig config) : config_(std::move(config)) {}

SocketCanBus::~SocketCanBus() { close(); }

void SocketCanBus::close() noexcept {
  if (fd_ >= 0) {
    ::close(fd_);
    fd_ = -1;
  }
}

Status SocketCanBus::open() {
  close();
  if (config_.interface.empty() || config_.interface.size() >= IFNAMSIZ) return fail(Error::invalid_argument);
  if (config_.filters.size() > 512) return fail(Error::invalid_argument);  // CAN_RAW_FILTER_MAX
  const int fd = ::socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) return fail(Error::io_error);

  ifreq ifr{};
  std::memcpy(ifr.ifr_name, config_.interface.c_str(), config_.interface.size() + 1);
  if (::ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    ::close(fd);
    return fail(Error::not_connected);
  }
  const int ifindex = ifr.ifr_ifindex;

  bool ok_all = true;
  const int one = 1;
  ok_all &= apply_filters(fd);
  const can_err_mask_t err_mask = config_.receive_error_frames ? CAN_ERR_MASK : 0U;
  ok_all &= ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof(err_mask)) == 0;
  if (config_.receive_own_frames) {
    ok_all &= ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_RECV_OWN_MSGS, &one, sizeof(one)) == 0;
  }
  ok_all &= ::setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof(one)) == 0;
  ok_all &= ::setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof(one)) == 0;
  if (config_.receive_buffer_bytes > 0) {
    ok_all &= ::setsockopt(fd, SOL_SOCKET, SO_RCVBUF, &config_.receive_buffer_bytes,
                           sizeof(config_.receive_buffer_bytes)) == 0;
  }
  if (!ok_all) {
    ::close(fd);
    return fail(Error::io_error);
  }

  fd_enabled_ = false;
  if (config_.enable_fd && ::ioctl(fd, SIOCGIFMTU, &ifr) == 0 && ifr.ifr_mtu >= static_cast<int>(CANFD_MTU)) {
    fd_enabled_ = ::setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &one, sizeof(one)) == 0;
  }

  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifindex;
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) < 0) {
    const int err = errno;
    ::close(fd);
    return fail(is_gone(err) ? Error::not_connected : Error::io_error);
  }
  fd_ = fd;
  kernel_drops_seen_ = 0;
  lost_.store(false, std::memory_order_release);
  backoff_ns_ = 0;
  return ok();
}

void SocketCanBus::lose_interface() noexcept {
  // The kernel has unbound the socket (NETDEV_UNREGISTER); the socket itself, with its
  // filters and options, stays open and is bound again when the interface returns, so
  // no file descriptor changes under a thread that is sending.
  if (!lost_.exchange(true, std::memory_order_acq_rel)) vanished_.increment();
}

Status SocketCanBus::try_rebind(Nanoseconds wait_ns) noexcept {
  Nanoseconds now_ns = read_clock(CLOCK_MONOTONIC);
  if (backoff_ns_ == 0) {  // first attempt after the loss
    backoff_ns_ = config_.rebind_backoff_min_ns;
    next_rebind_ns_ = now_ns + backoff_ns_;
  }
  if (now_ns < next_rebind_ns_ && wait_ns > 0) {
    const timespec ts = ns_timespec(std::min(wait_ns, next_rebind_ns_ - now_ns));
    ::clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, nullptr);
    now_ns = read_clock(CLOCK_MONOTONIC);
  }
  if (now_ns < next_rebind_ns_) return fail(Error::not_connected);
  ifreq ifr{};
  std::memcpy(ifr.ifr_name, config_.interface.c_str(), config_.interface.size() + 1);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  if (::ioctl(fd_, SIOCGIFINDEX, &ifr) == 0 && apply_filters(fd_)) {
    addr.can_ifindex = ifr.ifr_ifindex;
    if (::bind(fd_, reinterpret_cast<const sockaddr*>(&addr), sizeof(addr)) == 0) {
      backoff_ns_ = 0;
      lost_.store(false, std::memory_order_release);
      rebinds_.increment();
      return ok();
    }
  }
  next_rebind_ns_ = now_ns + backoff_ns_;
  backoff_ns_ = std::min(backoff_ns_ * 2, config_.rebind_backoff_max_ns);
  return fail(Error::not_connected);
}

Status SocketCanBus::send(const CanFrame& frame) {
  if (fd_ < 0 || lost_.load(std::memory_order_acquire)) return fail(Error::not_connected);
  if (frame.fd ? (!fd_enabled_ || frame.len > CANFD_MAX_DLEN) : frame.len > CAN_MAX_DLEN) {
    return fail(Error::unsupported);
  }
  canfd_frame raw{};
  if (frame.error_frame) {
    raw.can_id = (frame.id & CAN_ERR_MASK) | CAN_ERR_FLAG;
  } else if (frame.extended) {
    raw.can_id = (frame.id & CAN_EFF_MASK) | CAN_EFF_FLAG;
  } else {
    raw.can_id = frame.id & CAN_SFF_MASK;
  }
  raw.len = frame.len;
  std::memcpy(raw.data, frame.data.data(), frame.len);
  const std::size_t size = frame.fd ? CANFD_MTU : CAN_MTU;

  for (int attempt = 0;; ++attempt) {
    const ssize_t n = ::send(fd_, &raw, size, MSG_DONTWAIT);
    if (n == static_cast<ssize_t>(size)) {
      tx_ok_.increment();
      return ok();
    }
    const int err = n < 0 ? errno : EIO;
    if (err == EINTR) continue;
    if (err != EAGAIN && err != ENOBUFS) {
      if (is_removed(err)) {
        lose_interface();
      } else if (!is_gone(err)) {
        io_errors_.increment();
      }
      return fail(is_gone(err) ? Error::not_connected : Error::io_error);
    }
    if (attempt >= config_.send_retries) {
      tx_dropped_.increment();
      return fail(Error::capacity_exceeded);
    }
    tx_retries_.increment();
    const timespec wait = ns_timespec(config_.send_retry_wait_ns);
    if (err == EAGAIN) {
      // The socket's send buffer is full: writable again as soon as the queue drains.
      pollfd pfd{fd_, POLLOUT, 0};
      ::ppoll(&pfd, 1, &wait, nullptr);
    } else {
      // ENOBUFS: the interface queue is full, and the socket stays "writable", so poll
      // would return at once. Wait the bounded time instead.
      ::clock_nanosleep(CLOCK_MONOTONIC, 0, &wait, nullptr);
    }
  }
}

Result<bool> SocketCanBus::receive(CanFrame& out, Nanoseconds timeout_ns) {
  if (fd_ < 0) return fail(Error::not_connected);
  if (lost_.load(std::memory_order_acquire)) {
    if (auto st = try_rebind(timeout_ns); !st) return fail(st.error());
  }
  canfd_frame raw{};
  iovec iov{&raw, sizeof(raw)};
  alignas(cmsghdr) unsigned char control[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(std::uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;

  ssize_t n = -1;
  for (int pass = 0; pass < 2; ++pass) {
    msg.msg_control = control;
    msg.msg_controllen = sizeof(control);
    n = ::recvmsg(fd_, &msg, MSG_DONTWAIT);
    if (n >= 0) break;
    const int err = errno;
    if (err != EAGAIN && err != EINTR) {
      if (is_removed(err)) {
        lose_interface();
      } else if (!is_gone(err)) {
        io_errors_.increment();
      }
      return fail(is_gone(err) ? Error::not_connected : Error::io_error);
    }
    if (pass == 1 || timeout_ns <= 0) return false;
    pollfd pfd{fd_, POLLIN, 0};
    const timespec wait = ns_timespec(timeout_ns);
    const int r = ::ppoll(&pfd, 1, &wait, nullptr);
    if (r == 0) return false;
    if (r < 0 && errno != EINTR) {
      io_errors_.increment();
      return fail(Error::io_error);
    }
  }
  if (n != static_cast<ssize_t>(CAN_MTU) && n != static_cast<ssize_t>(CANFD_MTU)) {
    io_errors_.increment();
    return fail(Error::io_error);
  }
  const Nanoseconds real_now_ns = read_clock(CLOCK_REALTIME);
  const Nanoseconds mono_now_ns = read_clock(CLOCK_MONOTONIC);

  Nanoseconds stamp_ns = mono_now_ns;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) continue;
    if (c->cmsg_type == SO_TIMESTAMPNS) {
      timespec ts{};
      std::memcpy(&ts, CMSG_DATA(c), sizeof(ts));
      stamp_ns = realtime_stamp_to_monotonic(timespec_ns(ts), real_now_ns, mono_now_ns);
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      std::uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(c), sizeof(drops));
      // The kernel reports the socket's cumulative drop count (wrapping uint32).
      rx_overflow_.increment(static_cast<std::uint32_t>(drops - kernel_drops_seen_));
      kernel_drops_seen_ = drops;
    }
  }

  out.fd = n == static_cast<ssize_t>(CANFD_MTU);
  out.error_frame = (raw.can_id & CAN_ERR_FLAG) != 0U;
  out.extended = !out.error_frame && (raw.can_id & CAN_EFF_FLAG) != 0U;
  out.id = out.error_frame ? (raw.can_id & CAN_ERR_MASK)
           : out.extended  ? (raw.can_id & CAN_EFF_MASK)
                           : (raw.can_id & CAN_SFF_MASK);
  const std::uint8_t max_len = out.fd ? CANFD_MAX_DLEN : CAN_MAX_DLEN;
  out.len = raw.len > max_len ? max_len : raw.len;
  out.data = {};
  std::memcpy(out.data.data(), raw.data, out.len);
  out.stamp_ns = stamp_ns;

  if (out.error_frame) {
    error_frames_.increment();
    const CanErrorEffect effect = tracker_.apply(out);
    if (effect.entered_bus_off) bus_off_.increment();
    if (effect.recovered) recoveries_.increment();
    if (effect.controller_overflow) rx_overflow_.increment();
    state_.store(effect.state, std::memory_order_relaxed);
  } else {
    rx_ok_.increment();
  }
  return true;
}

CanCounters SocketCanBus::counters() const {
  CanCounters c;
  c.tx_ok = tx_ok_.value();
  c.tx_dropped = tx_dropped_.value();
  c.tx_retries = tx_retries_.value();
  c.rx_ok = rx_ok_.value();
  c.rx_overflow = rx_overflow_.value();
  c.error_frames = error_frames_.value();
  c.bus_off = bus_off_.value();
  c.recoveries = recoveries_.value();
  return c;
}

}  // namespace footing::hal
