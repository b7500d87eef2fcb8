#include "footing/platform/record_queue.hpp"

#include <pthread.h>
#include <poll.h>
#include <sys/eventfd.h>
#include <unistd.h>

#include <cstring>

namespace footing::platform {

namespace {
constexpr int kIdleWaitMs = 100;
}

RecordChannel::RecordChannel(std::size_t slots, std::size_t max_payload, int wake_fd)
    : max_payload_(max_payload), wake_fd_(wake_fd), pool_(slots, [max_payload](std::size_t) {
        Chunk c;
        c.data.resize(max_payload);
        return c;
      }) {}

bool RecordChannel::submit(StreamId stream, Nanoseconds stamp_ns, std::span<const std::byte> payload) noexcept {
  submitted_.increment();
  if (payload.size() > max_payload_) {
    dropped_.increment();
    return false;
  }
  Chunk& c = pool_.producer_slot();
  c.stream = stream;
  c.stamp_ns = stamp_ns;
  c.size = payload.size();
  if (!payload.empty()) std::memcpy(c.data.data(), payload.data(), payload.size());
  if (!pool_.publish()) {
    dropped_.increment();
    return false;
  }
  const std::uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
  return true;
}

Recorder::Recorder(std::unique_ptr<RecordWriter> writer)
    : writer_(std::move(writer)), wake_fd_(::eventfd(0, EFD_CLOEXEC | EFD_NONBLOCK)) {}

Recorder::~Recorder() {
  stop();
  if (wake_fd_ >= 0) ::close(wake_fd_);
}

RecordChannel& Recorder::add_channel(std::size_t slots, std::size_t max_payload) {
  channels_.push_back(std::unique_ptr<RecordChannel>(new RecordChannel(slots, max_payload, wake_fd_)));
  return *channels_.back();
}

void Recorder::start() {
  if (thread_.joinable()) return;
  stopping_.store(false, std::memory_order_release);
  thread_ = std::thread([this] {
    ::pthread_setname_np(::pthread_self(), "footing-record");
    run();
  });
}

void Recorder::stop() {
  if (!thread_.joinable()) return;
  stopping_.store(true, std::memory_order_release);
  const std::uint64_t one = 1;
  (void)!::write(wake_fd_, &one, sizeof one);
  thread_.join();
  (void)writer_->flush();
}

bool Recorder::drain() noexcept {
  bool any = false;
  for (auto& ch : channels_) {
    while (RecordChannel::Chunk* c = ch->pool_.consume()) {
      any = true;
      if (writer_->write(c->stream, c->stamp_ns, std::span<const std::byte>(c->data.data(), c->size))) {
        written_.increment();
      } else {
        write_errors_.increment();
      }
    }
    ch->pool_.release();
  }
  return any;
}

void Recorder::run() noexcept {
  for (;;) {
    const bool stopping = stopping_.load(std::memory_order_acquire);
    const bool any = drain();
    if (stopping && !any) return;  // everything submitted before stop() is on disk
    if (!any) {
      pollfd p{wake_fd_, POLLIN, 0};
      if (::poll(&p, 1, kIdleWaitMs) > 0) {
        std::uint64_t n = 0;
        (void)!::read(wake_fd_, &n, sizeof n);
      }
    }
  }
}

}  // namespace footing::platform
