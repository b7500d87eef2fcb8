// Optional real-time set-up from configuration: SCHED_FIFO priorities and CPU pinning for
// the calling thread, and locked memory for the process. Start-up only (messages
// allocate). Each call either fully succeeds or changes nothing and says why, naming
// the privilege that is missing: SCHED_FIFO needs CAP_SYS_NICE (granted by the systemd
// unit as an ambient capability) or an RLIMIT_RTPRIO at least the priority; mlockall
// needs CAP_IPC_LOCK or an RLIMIT_MEMLOCK that covers the process.
#pragma once

#include <string>

#include "footing/core/error.hpp"
#include "footing/platform/config.hpp"

namespace footing::platform {

struct RealtimeError {
  Error code = Error::unsupported;  // unsupported: not permitted; invalid_argument: bad value
  int errno_value = 0;              // from the failing call, 0 when refused before it
  std::string message;              // one line for the log, names what to change
};

using RealtimeStatus = std::expected<void, RealtimeError>;

// SCHED_FIFO at `priority` (1..99) for the calling thread.
RealtimeStatus set_thread_fifo(int priority);
// Back to SCHED_OTHER for the calling thread.
RealtimeStatus set_thread_normal();
// Restricts the calling thread to `cpu` (0..CPU_SETSIZE-1, and online).
RealtimeStatus pin_thread_to_cpu(int cpu);
// mlockall(MCL_CURRENT | MCL_FUTURE).
RealtimeStatus lock_process_memory();
// Priority (0: leave) then pinning (-1: leave) for the calling thread.
RealtimeStatus apply_thread_realtime(const ThreadRealtime& t);

// The message for a refused call (exposed for tests): op is "SCHED_FIFO", "CPU pinning"
// or "mlockall"; value is the priority or CPU.
RealtimeError realtime_error(const char* op, int errno_value, int value);

}  // namespace footing::platform
