// Helpers for the test programs that run inside the test VM (tests/kernel): spawning
// peer programs, waiting on an observable condition with a deadline, reading files.
#pragma once

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <time.h>

#include <cstdint>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <sstream>
#include <string>
#include <vector>

extern char** environ;

namespace guest {

inline std::int64_t mono_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

// Starts a program (argv[0] is looked up in PATH), standard output to out_path and
// standard error to err_path if given.
inline pid_t spawn(std::initializer_list<std::string> args, const std::string& out_path = {},
                   const std::string& err_path = {}) {
  std::vector<std::string> store(args);
  std::vector<char*> argv;
  for (auto& s : store) argv.push_back(s.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t fa;
  posix_spawn_file_actions_init(&fa);
  if (!out_path.empty()) {
    posix_spawn_file_actions_addopen(&fa, 1, out_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  if (!err_path.empty()) {
    posix_spawn_file_actions_addopen(&fa, 2, err_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  }
  pid_t pid = -1;
  if (posix_spawnp(&pid, argv[0], &fa, nullptr, argv.data(), environ) != 0) pid = -1;
  posix_spawn_file_actions_destroy(&fa);
  return pid;
}

// Exit status of a finished child (-1: killed by a signal or not waitable).
inline int wait_exit(pid_t pid) {
  int st = 0;
  if (waitpid(pid, &st, 0) != pid) return -1;
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

inline int stop(pid_t pid) {
  kill(pid, SIGTERM);
  return wait_exit(pid);
}

inline int run(std::initializer_list<std::string> args) {
  const pid_t pid = spawn(args);
  return pid < 0 ? -1 : wait_exit(pid);
}

inline std::string read_file(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Repeats `step` (which does one bounded wait of its own, or none) until `done` holds or
// the deadline passes. Returns whether `done` held: synchronisation on an observable
// condition, never on elapsed time.
inline bool until(const std::function<bool()>& done, const std::function<void()>& step,
                  std::int64_t deadline_ns = 10'000'000'000) {
  const std::int64_t end = mono_ns() + deadline_ns;
  while (!done()) {
    if (mono_ns() > end) return false;
    step();
  }
  return true;
}

// One bounded wait (20 ms) for use as an `until` step when nothing better can be waited on.
inline void brief_wait() { poll(nullptr, 0, 20); }

}  // namespace guest
