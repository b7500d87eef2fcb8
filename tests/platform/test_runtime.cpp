// sd_notify datagrams (path and abstract sockets, watchdog pacing), SIGINT/SIGTERM
// through the signalfd, and the realtime calls' refusals.
#include <catch2/catch.hpp>

#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <sys/syscall.h>
#include <sys/un.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <thread>

#include "alloc_counter.hpp"
#include "footing/platform/realtime.hpp"
#include "footing/platform/realtime_signals.hpp"
#include "footing/platform/sd_notify.hpp"

using namespace footing;
using namespace footing::platform;

namespace {

// A datagram socket standing in for systemd's notify socket.
struct FakeSystemd {
  int fd = -1;
  std::string name;  // as it would appear in $NOTIFY_SOCKET
  explicit FakeSystemd(bool abstract) {
    fd = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    REQUIRE(fd >= 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::string path = "footing-notify-" + std::to_string(::getpid()) + (abstract ? "-abs" : "");
    socklen_t len = 0;
    if (abstract) {
      std::memcpy(addr.sun_path + 1, path.data(), path.size());
      len = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + path.size());
      name = "@" + path;
    } else {
      path = (std::filesystem::temp_directory_path() / path).string();
      ::unlink(path.c_str());
      std::memcpy(addr.sun_path, path.data(), path.size());
      len = static_cast<socklen_t>(sizeof addr);
      name = path;
    }
    REQUIRE(::bind(fd, reinterpret_cast<sockaddr*>(&addr), len) == 0);
  }
  ~FakeSystemd() {
    ::close(fd);
    if (!name.empty() && name.front() == '/') ::unlink(name.c_str());
  }
  std::string receive() const {
    char buf[512];
    const ssize_t n = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT);
    return n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : std::string();
  }
};

}  // namespace

TEST_CASE("sd_notify over a filesystem socket", "[sd_notify]") {
  FakeSystemd systemd(false);
  SdNotifier n(systemd.name);
  REQUIRE(n.enabled());
  REQUIRE(n.ready());
  CHECK(systemd.receive() == "READY=1");
  REQUIRE(n.stopping());
  CHECK(systemd.receive() == "STOPPING=1");
  CHECK(n.sent() == 2);
}

TEST_CASE("sd_notify over an abstract socket", "[sd_notify]") {
  FakeSystemd systemd(true);
  SdNotifier n(systemd.name);
  REQUIRE(n.notify("STATUS=warming up\nREADY=1"));
  CHECK(systemd.receive() == "STATUS=warming up\nREADY=1");
}

TEST_CASE("sd_notify from the environment, with the watchdog paced at half its timeout", "[sd_notify]") {
  FakeSystemd systemd(false);
  ::setenv("NOTIFY_SOCKET", systemd.name.c_str(), 1);
  ::setenv("WATCHDOG_USEC", "2000000", 1);
  ::setenv("WATCHDOG_PID", std::to_string(::getpid()).c_str(), 1);
  SdNotifier n = SdNotifier::from_environment();
  CHECK(n.watchdog_timeout_ns() == 2 * kNsPerS);
  footing::test::AllocationCounter counter;
  REQUIRE(n.kick_watchdog(10 * kNsPerS));  // first kick goes at once
  REQUIRE(n.kick_watchdog(10 * kNsPerS + kNsPerS / 2));
  REQUIRE(n.kick_watchdog(11 * kNsPerS - 1));
  REQUIRE(n.kick_watchdog(11 * kNsPerS));  // half the timeout later
  CHECK(counter.allocations() == 0);
  CHECK(systemd.receive() == "WATCHDOG=1");
  CHECK(systemd.receive() == "WATCHDOG=1");
  CHECK(systemd.receive().empty());

  // A watchdog meant for another process is not ours to feed.
  ::setenv("WATCHDOG_PID", "1", 1);
  CHECK(SdNotifier::from_environment().watchdog_timeout_ns() == 0);
  ::unsetenv("NOTIFY_SOCKET");
  ::unsetenv("WATCHDOG_USEC");
  ::unsetenv("WATCHDOG_PID");
  SdNotifier off = SdNotifier::from_environment();
  CHECK_FALSE(off.enabled());
  CHECK(off.ready());  // outside systemd: a successful no-op
}

TEST_CASE("a notify socket that went away is an io_error, counted", "[sd_notify]") {
  SdNotifier n("/nonexistent/notify");
  REQUIRE(n.enabled());
  auto r = n.ready();
  REQUIRE_FALSE(r);
  CHECK(r.error() == Error::io_error);
  CHECK(n.errors() == 1);
}

TEST_CASE("SIGTERM and SIGINT become a stop request through the signalfd", "[signals]") {
  for (int sig : {SIGTERM, SIGINT}) {
    auto stop = StopSignals::install();
    REQUIRE(stop.has_value());
    auto first = (*stop)->wait(0);
    REQUIRE(first.has_value());
    CHECK_FALSE(*first);  // no signal yet: the timed wait just times out
    REQUIRE(::kill(::getpid(), sig) == 0);  // blocked: stays pending for the signalfd
    auto r = (*stop)->wait(kNsPerS);
    REQUIRE(r.has_value());
    CHECK(*r);
    CHECK((*stop)->stop_signal() == sig);
    CHECK((*stop)->stop_requested());
  }
}

TEST_CASE("a second copy of the stop signal does not kill the process once it is stopping", "[signals]") {
  sigset_t both;
  sigemptyset(&both);
  sigaddset(&both, SIGINT);
  sigaddset(&both, SIGTERM);
  {
    auto stop = StopSignals::install();
    REQUIRE(stop.has_value());
    REQUIRE(::kill(::getpid(), SIGINT) == 0);
    auto r = (*stop)->wait(kNsPerS);
    REQUIRE(r.has_value());
    CHECK(*r);
    REQUIRE(::kill(::getpid(), SIGINT) == 0);  // the process group's copy, after the first was read
  }  // with the mask restored here, the pending SIGINT would end this test program
  sigset_t pending;
  sigemptyset(&pending);
  REQUIRE(::sigpending(&pending) == 0);
  CHECK(sigismember(&pending, SIGINT) == 1);  // still blocked, still pending
  const timespec now{0, 0};
  CHECK(::sigtimedwait(&both, nullptr, &now) == SIGINT);  // consume it, then unblock as before
  REQUIRE(::pthread_sigmask(SIG_UNBLOCK, &both, nullptr) == 0);
}

TEST_CASE("request_stop wakes a waiter on another thread", "[signals]") {
  if (FOOTING_UNDER_EMULATION) {
    WARN("skipped under qemu-user: multi-threaded test programs hang there on this machine");
    return;
  }
  auto stop = StopSignals::install();
  REQUIRE(stop.has_value());
  StopSignals& s = **stop;
  std::thread t([&] { s.request_stop(); });
  auto r = s.wait(60 * kNsPerS);  // returns as soon as the eventfd fires
  t.join();
  REQUIRE(r.has_value());
  CHECK(*r);
  CHECK(s.stop_signal() == 0);
}

TEST_CASE("realtime: invalid values are refused before any system call", "[realtime]") {
  auto r = set_thread_fifo(100);
  REQUIRE_FALSE(r);
  CHECK(r.error().code == Error::invalid_argument);
  // Refused before the system call: no strerror text in the message.
  CHECK(r.error().message == "SCHED_FIFO priority 100 refused (valid: 1..99)");
  auto c = pin_thread_to_cpu(-2);
  REQUIRE_FALSE(c);
  CHECK(c.error().code == Error::invalid_argument);
}

TEST_CASE("realtime: pinning to CPU 0 works; an offline CPU is refused with a clear message", "[realtime]") {
  if (FOOTING_UNDER_EMULATION) {
    WARN("skipped under qemu-user: multi-threaded test programs hang there on this machine");
    return;
  }
  std::thread t([] {
    auto r = pin_thread_to_cpu(0);
    CHECK(r.has_value());
    cpu_set_t set;
    CPU_ZERO(&set);
    REQUIRE(::pthread_getaffinity_np(::pthread_self(), sizeof set, &set) == 0);
    CHECK(CPU_COUNT(&set) == 1);
    CHECK(CPU_ISSET(0, &set));
    auto bad = pin_thread_to_cpu(1000);
    REQUIRE_FALSE(bad);
    CHECK(bad.error().code == Error::invalid_argument);
    CHECK(bad.error().message.find("pinning to CPU 1000 refused") == 0);
    CHECK(bad.error().message.find("this machine has CPUs 0..") != std::string::npos);
  });
  t.join();
}

TEST_CASE("realtime: SCHED_FIFO without CAP_SYS_NICE and RLIMIT_RTPRIO is refused, naming both", "[realtime]") {
  // In a child process: drop CAP_SYS_NICE (if we have it) and the rtprio limit, then try.
  const pid_t child = ::fork();
  REQUIRE(child >= 0);
  if (child == 0) {
    rlimit zero{0, 0};
    ::setrlimit(RLIMIT_RTPRIO, &zero);
    __user_cap_header_struct hdr{_LINUX_CAPABILITY_VERSION_3, 0};
    __user_cap_data_struct data[2]{};
    if (::syscall(SYS_capget, &hdr, data) == 0) {
      data[CAP_SYS_NICE / 32].effective &= ~(1U << (CAP_SYS_NICE % 32));
      data[CAP_SYS_NICE / 32].permitted &= ~(1U << (CAP_SYS_NICE % 32));
      (void)::syscall(SYS_capset, &hdr, data);
    }
    auto r = set_thread_fifo(80);
    if (r) ::_exit(10);  // must not have succeeded
    if (r.error().code != Error::unsupported ||
        r.error().message.find(std::strerror(EPERM)) == std::string::npos)
      ::_exit(11);
    if (r.error().message.find("CAP_SYS_NICE") == std::string::npos) ::_exit(12);
    if (r.error().message.find("RLIMIT_RTPRIO >= 80") == std::string::npos) ::_exit(13);
    ::_exit(0);
  }
  int status = 0;
  REQUIRE(::waitpid(child, &status, 0) == child);
  REQUIRE(WIFEXITED(status));
  CHECK(WEXITSTATUS(status) == 0);
}

TEST_CASE("realtime: the mlockall refusal names the limit to raise", "[realtime]") {
  const footing::DetailedError e = realtime_error("mlockall", ENOMEM, 0);
  CHECK(e.code == Error::unsupported);
  CHECK(e.message.find("CAP_IPC_LOCK") != std::string::npos);
  CHECK(e.message.find("LimitMEMLOCK") != std::string::npos);
}
