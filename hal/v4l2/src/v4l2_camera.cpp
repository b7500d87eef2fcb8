#include "footing/hal/v4l2/v4l2_camera.hpp"

#include <fcntl.h>
#include <linux/videodev2.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/mman.h>
#include <time.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <span>
#include <utility>

namespace footing::hal {

namespace {

constexpr std::size_t kMaxBuffers = 32;
constexpr int kMaxVideoNodes = 64;

int xioctl(int fd, unsigned long request, void* arg) noexcept {
  int r = 0;
  do {
    r = ::ioctl(fd, request, arg);
  } while (r < 0 && errno == EINTR);
  return r;
}

bool gone(int err) noexcept { return err == ENODEV || err == ENXIO || err == ENOENT; }

timespec ns_timespec(Nanoseconds ns) noexcept {
  if (ns < 0) ns = 0;
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(ns / kNsPerS);
  ts.tv_nsec = static_cast<long>(ns % kNsPerS);
  return ts;
}

std::uint32_t device_caps(const v4l2_capability& cap) noexcept {
  return (cap.capabilities & V4L2_CAP_DEVICE_CAPS) != 0U ? cap.device_caps : cap.capabilities;
}

std::string text(const __u8* s, std::size_t n) {
  return {reinterpret_cast<const char*>(s), strnlen(reinterpret_cast<const char*>(s), n)};
}

bool matches(const V4l2CameraConfig& c, const v4l2_capability& cap) {
  const std::uint32_t caps = device_caps(cap);
  if ((caps & V4L2_CAP_VIDEO_CAPTURE) == 0U || (caps & V4L2_CAP_STREAMING) == 0U) return false;
  if (!c.card_name.empty() && text(cap.card, sizeof cap.card).find(c.card_name) == std::string::npos) return false;
  if (!c.bus_info.empty() && text(cap.bus_info, sizeof cap.bus_info) != c.bus_info) return false;
  return true;
}

bool offers(const std::uint32_t* fourccs, std::size_t n, std::uint32_t f) noexcept {
  return std::find(fourccs, fourccs + n, f) != fourccs + n;
}

}  // namespace

V4l2Camera::V4l2Camera(V4l2CameraConfig config, const Clock& clock)
    : config_(std::move(config)), clock_(clock) {
  buffers_.resize(kMaxBuffers);
}

V4l2Camera::~V4l2Camera() { close_device(); }

Status V4l2Camera::start() {
  if (config_.width_px <= 0 || config_.height_px <= 0 || config_.frame_rate_hz <= 0 || config_.buffer_count < 2 ||
      static_cast<std::size_t>(config_.buffer_count) > kMaxBuffers || config_.formats.empty() ||
      config_.stall_timeout_ns <= 0 || config_.reopen_backoff_min_ns <= 0 ||
      config_.reopen_backoff_max_ns < config_.reopen_backoff_min_ns) {
    return fail(Error::invalid_argument);
  }
  close_device();
  if (auto st = open_and_stream(); !st) return st;
  started_ = true;
  backoff_ns_ = config_.reopen_backoff_min_ns;
  return ok();
}

void V4l2Camera::stop() {
  close_device();
  started_ = false;
}

void V4l2Camera::close_device() noexcept {
  if (fd_ < 0) return;
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  xioctl(fd_, VIDIOC_STREAMOFF, &type);
  for (std::size_t i = 0; i < mapped_; ++i) ::munmap(buffers_[i].start, buffers_[i].length);
  mapped_ = 0;
  v4l2_requestbuffers req{};
  req.count = 0;
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  xioctl(fd_, VIDIOC_REQBUFS, &req);
  ::close(fd_);
  fd_ = -1;
}

Status V4l2Camera::open_and_stream() {
  // 1. The device: the configured path, or the first capture node that matches.
  int fd = -1;
  v4l2_capability cap{};
  std::string path = config_.device;
  if (!path.empty()) {
    fd = ::open(path.c_str(), O_RDWR | O_NONBLOCK | O_CLOEXEC);
    if (fd < 0) return fail(gone(errno) || errno == EACCES ? Error::not_connected : Error::io_error);
    if (xioctl(fd, VIDIOC_QUERYCAP, &cap) < 0) {
      const int err = errno;
      ::close(fd);
      return fail(gone(err) ? Error::not_connected : Error::unsupported);
    }
    if (!matches(config_, cap)) {
      ::close(fd);
      return fail(Error::unsupported);
    }
  } else {
    for (int n = 0; n < kMaxVideoNodes && fd < 0; ++n) {
      char name[32];
      std::snprintf(name, sizeof name, "/dev/video%d", n);
      const int f = ::open(name, O_RDWR | O_NONBLOCK | O_CLOEXEC);
      if (f < 0) continue;
      if (xioctl(f, VIDIOC_QUERYCAP, &cap) == 0 && matches(config_, cap)) {
        fd = f;
        path = name;
      } else {
        ::close(f);
      }
    }
    if (fd < 0) return fail(Error::not_connected);
  }
  fd_ = fd;
  auto bail = [this](Error e) {
    close_device();
    return fail(e);
  };

  negotiated_ = {};
  negotiated_.device_path = path;
  negotiated_.driver = text(cap.driver, sizeof cap.driver);
  negotiated_.card = text(cap.card, sizeof cap.card);
  negotiated_.bus_info = text(cap.bus_info, sizeof cap.bus_info);

  // 2. The pixel format: the first preferred one the device offers.
  std::uint32_t fourccs[64];
  std::size_t n_fourccs = 0;
  for (std::uint32_t i = 0; n_fourccs < 64; ++i) {
    v4l2_fmtdesc desc{};
    desc.index = i;
    desc.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    if (xioctl(fd_, VIDIOC_ENUM_FMT, &desc) < 0) break;
    fourccs[n_fourccs++] = desc.pixelformat;
  }
  std::uint32_t chosen = 0;
  for (PixelFormat f : config_.formats) {
    const std::uint32_t candidates[2] = {
        f == PixelFormat::yuyv ? V4L2_PIX_FMT_YUYV : f == PixelFormat::rgb24 ? V4L2_PIX_FMT_RGB24 : V4L2_PIX_FMT_MJPEG,
        f == PixelFormat::mjpeg ? V4L2_PIX_FMT_JPEG : 0U};
    for (std::uint32_t c : candidates) {
      if (c != 0U && offers(fourccs, n_fourccs, c)) {
        chosen = c;
        negotiated_.format = f;
        break;
      }
    }
    if (chosen != 0U) break;
  }
  if (chosen == 0U) return bail(Error::unsupported);

  // 3. Size: the configured one exactly (calibration depends on it).
  v4l2_format fmt{};
  fmt.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  fmt.fmt.pix.width = static_cast<std::uint32_t>(config_.width_px);
  fmt.fmt.pix.height = static_cast<std::uint32_t>(config_.height_px);
  fmt.fmt.pix.pixelformat = chosen;
  fmt.fmt.pix.field = V4L2_FIELD_NONE;
  if (xioctl(fd_, VIDIOC_S_FMT, &fmt) < 0) return bail(gone(errno) ? Error::not_connected : Error::io_error);
  if (fmt.fmt.pix.pixelformat != chosen || fmt.fmt.pix.width != static_cast<std::uint32_t>(config_.width_px) ||
      fmt.fmt.pix.height != static_cast<std::uint32_t>(config_.height_px)) {
    return bail(Error::unsupported);
  }
  negotiated_.fourcc = chosen;
  negotiated_.width_px = config_.width_px;
  negotiated_.height_px = config_.height_px;
  negotiated_.bytes_per_line = fmt.fmt.pix.bytesperline;
  if (negotiated_.bytes_per_line == 0U) {
    negotiated_.bytes_per_line =
        static_cast<std::uint32_t>(packed_stride_bytes(negotiated_.format, config_.width_px));
  }

  // 4. Frame rate, where the device lets us choose it.
  v4l2_streamparm parm{};
  parm.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_G_PARM, &parm) == 0 && (parm.parm.capture.capability & V4L2_CAP_TIMEPERFRAME) != 0U) {
    parm.parm.capture.timeperframe.numerator = 1;
    parm.parm.capture.timeperframe.denominator = static_cast<std::uint32_t>(config_.frame_rate_hz);
    xioctl(fd_, VIDIOC_S_PARM, &parm);
  }
  if (xioctl(fd_, VIDIOC_G_PARM, &parm) == 0 && parm.parm.capture.timeperframe.numerator != 0U) {
    negotiated_.frame_rate_hz = static_cast<double>(parm.parm.capture.timeperframe.denominator) /
                                static_cast<double>(parm.parm.capture.timeperframe.numerator);
  }

  // 5. Controls (absent ones are counted, not fatal).
  if (auto st = apply_controls(); !st) return bail(st.error());

  // 6. Buffers: request, map, queue; then stream.
  v4l2_requestbuffers req{};
  req.count = static_cast<std::uint32_t>(config_.buffer_count);
  req.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  req.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_REQBUFS, &req) < 0) return bail(gone(errno) ? Error::not_connected : Error::io_error);
  if (req.count < 2U) return bail(Error::unsupported);
  const std::size_t count = std::min<std::size_t>(req.count, kMaxBuffers);
  for (std::uint32_t i = 0; i < count; ++i) {
    v4l2_buffer buf{};
    buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
    buf.memory = V4L2_MEMORY_MMAP;
    buf.index = i;
    if (xioctl(fd_, VIDIOC_QUERYBUF, &buf) < 0) return bail(Error::io_error);
    void* p = ::mmap(nullptr, buf.length, PROT_READ | PROT_WRITE, MAP_SHARED, fd_, static_cast<off_t>(buf.m.offset));
    if (p == MAP_FAILED) return bail(Error::io_error);
    buffers_[i] = {p, buf.length};
    mapped_ = i + 1;
    if (xioctl(fd_, VIDIOC_QBUF, &buf) < 0) return bail(Error::io_error);
    negotiated_.monotonic_stamps =
        (buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  }
  negotiated_.buffers = static_cast<int>(count);
  v4l2_buf_type type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  if (xioctl(fd_, VIDIOC_STREAMON, &type) < 0) return bail(gone(errno) ? Error::not_connected : Error::io_error);
  sequence_.reset();
  last_frame_ns_ = clock_.now_ns();
  return ok();
}

Status V4l2Camera::apply_controls() {
  auto set = [this](std::uint32_t id, std::int32_t value) {
    v4l2_queryctrl q{};
    q.id = id;
    if (xioctl(fd_, VIDIOC_QUERYCTRL, &q) < 0 || (q.flags & V4L2_CTRL_FLAG_DISABLED) != 0U) {
      controls_unavailable_.increment();
      return;
    }
    v4l2_control c{};
    c.id = id;
    c.value = std::clamp(value, q.minimum, q.maximum);
    if (xioctl(fd_, VIDIOC_S_CTRL, &c) < 0) {
      controls_rejected_.increment();
    } else {
      controls_set_.increment();
    }
  };
  if (config_.auto_exposure) {
    set(V4L2_CID_EXPOSURE_AUTO, *config_.auto_exposure ? V4L2_EXPOSURE_APERTURE_PRIORITY : V4L2_EXPOSURE_MANUAL);
  }
  if (config_.exposure_100us) set(V4L2_CID_EXPOSURE_ABSOLUTE, *config_.exposure_100us);
  if (config_.auto_white_balance) set(V4L2_CID_AUTO_WHITE_BALANCE, *config_.auto_white_balance ? 1 : 0);
  if (config_.white_balance_k) set(V4L2_CID_WHITE_BALANCE_TEMPERATURE, *config_.white_balance_k);
  for (const V4l2ControlSetting& c : config_.extra_controls) set(c.id, c.value);
  return ok();
}

void V4l2Camera::lose_device(bool stalled) noexcept {
  close_device();
  (stalled ? stalls_ : vanished_).increment();
  backoff_ns_ = config_.reopen_backoff_min_ns;
  next_reopen_ns_ = clock_.now_ns();
}

Result<bool> V4l2Camera::try_reopen(Nanoseconds now_ns) {
  if (now_ns < next_reopen_ns_) return fail(Error::not_connected);
  if (auto st = open_and_stream(); !st) {
    reopen_failures_.increment();
    next_reopen_ns_ = now_ns + backoff_ns_;
    backoff_ns_ = std::min(backoff_ns_ * 2, config_.reopen_backoff_max_ns);
    return fail(Error::not_connected);
  }
  reopens_.increment();
  backoff_ns_ = config_.reopen_backoff_min_ns;
  return false;
}

Result<bool> V4l2Camera::read_frame(ImageRgb8& out, Nanoseconds timeout_ns, Nanoseconds decode_from_ns) {
  if (!started_) return fail(Error::invalid_argument);
  Nanoseconds now_ns = clock_.now_ns();
  if (fd_ < 0) {
    // Reopening: wait (bounded by the timeout) for the next attempt, then try.
    if (now_ns < next_reopen_ns_ && timeout_ns > 0) {
      const timespec ts = ns_timespec(std::min(timeout_ns, next_reopen_ns_ - now_ns));
      ::clock_nanosleep(CLOCK_MONOTONIC, 0, &ts, nullptr);
      now_ns = clock_.now_ns();
    }
    return try_reopen(now_ns);
  }

  const Nanoseconds stall_at_ns = last_frame_ns_ + config_.stall_timeout_ns;
  pollfd pfd{fd_, POLLIN, 0};
  const timespec wait = ns_timespec(std::min(timeout_ns, stall_at_ns - now_ns));
  const int r = ::ppoll(&pfd, 1, &wait, nullptr);
  if (r < 0) {
    if (errno == EINTR) return false;
    io_errors_.increment();
    lose_device(false);
    return fail(Error::not_connected);
  }
  if (r == 0) {
    if (clock_.now_ns() >= stall_at_ns) {
      lose_device(true);
      return fail(Error::not_connected);
    }
    return false;
  }

  v4l2_buffer buf{};
  buf.type = V4L2_BUF_TYPE_VIDEO_CAPTURE;
  buf.memory = V4L2_MEMORY_MMAP;
  if (xioctl(fd_, VIDIOC_DQBUF, &buf) < 0) {
    const int err = errno;
    if (err == EAGAIN && (pfd.revents & (POLLERR | POLLHUP | POLLNVAL)) == 0) return false;
    // POLLERR with nothing to dequeue, ENODEV (unplugged, unbound) or EIO: the device
    // is gone or broken. Reopen.
    if (!gone(err) && err != EAGAIN) io_errors_.increment();
    lose_device(false);
    return fail(Error::not_connected);
  }
  const Nanoseconds dequeued_ns = clock_.now_ns();
  const bool mono = (buf.flags & V4L2_BUF_FLAG_TIMESTAMP_MASK) == V4L2_BUF_FLAG_TIMESTAMP_MONOTONIC;
  const Nanoseconds stamp_ns = mono ? timeval_to_ns(buf.timestamp.tv_sec, buf.timestamp.tv_usec) : dequeued_ns;
  const std::uint32_t sequence = buf.sequence;  // QBUF below overwrites buf
  frames_dropped_.increment(sequence_.observe(sequence));
  last_frame_ns_ = dequeued_ns;

  Status converted = ok();
  bool decoded = false;
  if ((buf.flags & V4L2_BUF_FLAG_ERROR) != 0U || buf.index >= mapped_) {
    converted = fail(Error::parse_error);
  } else {
    const std::span<const std::uint8_t> bytes(static_cast<const std::uint8_t*>(buffers_[buf.index].start),
                                              std::min<std::size_t>(buf.bytesused, buffers_[buf.index].length));
    notify_raw({.width = static_cast<int>(negotiated_.width_px),
                .height = static_cast<int>(negotiated_.height_px),
                .bytes_per_line = negotiated_.format == PixelFormat::mjpeg ? 0
                                                                           : static_cast<int>(negotiated_.bytes_per_line),
                .fourcc = fourcc_of(negotiated_.format),
                .sequence = sequence,
                .stamp_ns = stamp_ns,
                .data = bytes.data(),
                .size = bytes.size()});
    if (stamp_ns >= decode_from_ns) {
      if (out.width != negotiated_.width_px || out.height != negotiated_.height_px) {
        out.resize(negotiated_.width_px, negotiated_.height_px);  // first frame only
      }
      converted = decode_frame(negotiated_.format, bytes, negotiated_.bytes_per_line, mjpeg_, out);
      decoded = true;
    }
  }
  if (xioctl(fd_, VIDIOC_QBUF, &buf) < 0) {
    const int err = errno;
    if (!gone(err)) io_errors_.increment();
    lose_device(false);
    return fail(Error::not_connected);
  }
  if (!converted) {
    decode_errors_.increment();
    return fail(Error::parse_error);
  }
  if (!decoded) {
    frames_not_decoded_.increment();
    return false;
  }
  out.stamp_ns = stamp_ns;
  out.sequence = sequence;
  frames_ok_.increment();
  return true;
}

V4l2CameraCounters V4l2Camera::all_counters() const {
  V4l2CameraCounters c;
  c.camera.frames_ok = frames_ok_.value();
  c.camera.frames_not_decoded = frames_not_decoded_.value();
  c.camera.frames_dropped = frames_dropped_.value();
  c.camera.decode_errors = decode_errors_.value();
  c.camera.stalls = stalls_.value();
  c.camera.reopens = reopens_.value();
  c.io_errors = io_errors_.value();
  c.vanished = vanished_.value();
  c.reopen_failures = reopen_failures_.value();
  c.controls_set = controls_set_.value();
  c.controls_unavailable = controls_unavailable_.value();
  c.controls_rejected = controls_rejected_.value();
  return c;
}

}  // namespace footing::hal
