// Optional real-time set-up from configuration: SCHED_FIFO priorities and CPU pinning for
// the calling thread, and locked memory for the process. Start-up only (messages
// allocate). Each call either fully succeeds or changes nothing and says why, naming
// the privilege that is missing: SCHED_FIFO needs CAP_SYS_NICE (granted by the systemd
// unit as an ambient capability) or an RLIMIT_RTPRIO at least the priority; mlockall
// needs CAP_IPC_LOCK or an RLIMIT_MEMLOCK that covers the process.
#pragma once

#include <string>

#include "footing/core/detailed_error.hpp"
#include "footing/platform/config.hpp"

namespace footing::platform {

// A refusal is a DetailedError: code unsupported (not permitted) or invalid_argument (a
// bad value); the message is one line for the log that names what to change and, when a
// system call refused, its strerror text.

// SCHED_FIFO at `priority` (1..99) for the calling thread.
Detailed<void> set_thread_fifo(int priority);
// Back to SCHED_OTHER for the calling thread.
Detailed<void> set_thread_normal();
// Restricts the calling thread to `cpu` (0..CPU_SETSIZE-1, and online).
Detailed<void> pin_thread_to_cpu(int cpu);
// mlockall(MCL_CURRENT | MCL_FUTURE).
Detailed<void> lock_process_memory();
// Priority (0: leave) then pinning (-1: leave) for the calling thread.
Detailed<void> apply_thread_realtime(const ThreadRealtime& t);

// The message for a refused call (exposed for tests): op is "SCHED_FIFO", "CPU pinning"
// or "mlockall"; value is the priority or CPU.
DetailedError realtime_error(const char* op, int errno_value, int value);

}  // namespace footing::platform
