#include "footing/platform/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

namespace footing::platform {

DetailedError realtime_error(const char* op, int errno_value, int value) {
  DetailedError e;
  const std::string reason = errno_value != 0 ? std::string(": ") + std::strerror(errno_value) : std::string();
  const std::string op_s = op;
  if (op_s == "SCHED_FIFO") {
    if (errno_value == EPERM) {
      e.code = Error::unsupported;
      e.message = "SCHED_FIFO priority " + std::to_string(value) + " refused" + reason +
                  " (needs CAP_SYS_NICE, which the systemd unit grants, or RLIMIT_RTPRIO >= " +
                  std::to_string(value) + "; or set realtime.enabled: false)";
    } else {
      e.code = Error::invalid_argument;
      e.message = "SCHED_FIFO priority " + std::to_string(value) + " refused" + reason + " (valid: 1..99)";
    }
  } else if (op_s == "CPU pinning") {
    e.code = errno_value == EPERM ? Error::unsupported : Error::invalid_argument;
    const long online = ::sysconf(_SC_NPROCESSORS_ONLN);
    e.message = "pinning to CPU " + std::to_string(value) + " refused" + reason + " (this machine has CPUs 0.." +
                std::to_string(online - 1) + "; cpu: -1 disables pinning)";
  } else {
    e.code = (errno_value == EPERM || errno_value == ENOMEM || errno_value == EAGAIN) ? Error::unsupported
                                                                                    : Error::invalid_argument;
    e.message = std::string("mlockall refused") + reason +
                " (needs CAP_IPC_LOCK or a larger RLIMIT_MEMLOCK, e.g. LimitMEMLOCK=infinity in the unit;"
                " or set realtime.lock_memory: false)";
  }
  return e;
}

Detailed<void> set_thread_fifo(int priority) {
  if (priority < 1 || priority > 99) return std::unexpected(realtime_error("SCHED_FIFO", 0, priority));
  sched_param p{};
  p.sched_priority = priority;
  const int r = ::pthread_setschedparam(::pthread_self(), SCHED_FIFO, &p);  // returns the errno
  if (r != 0) return std::unexpected(realtime_error("SCHED_FIFO", r, priority));
  return {};
}

Detailed<void> set_thread_normal() {
  sched_param p{};
  p.sched_priority = 0;
  const int r = ::pthread_setschedparam(::pthread_self(), SCHED_OTHER, &p);
  if (r != 0) return std::unexpected(realtime_error("SCHED_FIFO", r, 0));
  return {};
}

Detailed<void> pin_thread_to_cpu(int cpu) {
  if (cpu < 0 || cpu >= CPU_SETSIZE) return std::unexpected(realtime_error("CPU pinning", 0, cpu));
  cpu_set_t set;
  CPU_ZERO(&set);
  CPU_SET(static_cast<std::size_t>(cpu), &set);
  const int r = ::pthread_setaffinity_np(::pthread_self(), sizeof set, &set);
  if (r != 0) return std::unexpected(realtime_error("CPU pinning", r, cpu));
  return {};
}

Detailed<void> lock_process_memory() {
  if (::mlockall(MCL_CURRENT | MCL_FUTURE) != 0) return std::unexpected(realtime_error("mlockall", errno, 0));
  return {};
}

Detailed<void> apply_thread_realtime(const ThreadRealtime& t) {
  if (t.priority != 0) {
    if (auto r = set_thread_fifo(t.priority); !r) return r;
  }
  if (t.cpu >= 0) {
    if (auto r = pin_thread_to_cpu(t.cpu); !r) {
      if (t.priority != 0) (void)set_thread_normal();  // all or nothing
      return r;
    }
  }
  return {};
}

}  // namespace footing::platform
