// render_figures(): the report's matplotlib figures (report.hpp), drawn by
// bench/hil/tools/report_figures.py in a child process. posix_spawn with an argument
// vector, no shell: a report directory with spaces or quotes in its name stays one
// argument.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "footing/bench/hil/report.hpp"

extern char** environ;

#ifndef FOOTING_REPORT_FIGURES_SCRIPT
#define FOOTING_REPORT_FIGURES_SCRIPT "bench/hil/tools/report_figures.py"
#endif

namespace footing::bench::hil {

const char* default_figures_script() noexcept {
  return FOOTING_REPORT_FIGURES_SCRIPT;
}

FiguresResult render_figures(const std::string& dir, const std::string& python, const std::string& script) {
  const std::string later = "; draw them later with: " + python + " " + script + " " + dir;
  if (::access(python.c_str(), X_OK) != 0) {
    return {FiguresOutcome::no_python,
            "figures skipped: no " + python + " (the quick-look PNGs stay)" + later};
  }
  if (::access(script.c_str(), R_OK) != 0) {
    return {FiguresOutcome::no_script, "figures skipped: " + script + ": " + std::strerror(errno)};
  }
  std::string a0 = python, a1 = script, a2 = dir;
  char* argv[] = {a0.data(), a1.data(), a2.data(), nullptr};
  pid_t pid = 0;
  if (const int e = ::posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv, environ); e != 0) {
    return {FiguresOutcome::failed, "figures: cannot run " + python + ": " + std::strerror(e)};
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR)
      return {FiguresOutcome::failed, std::string("figures: waitpid: ") + std::strerror(errno)};
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
    return {FiguresOutcome::rendered, ""};  // the script said what it wrote
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3) {
    return {FiguresOutcome::no_matplotlib,
            "figures skipped: python3-matplotlib is not installed (scripts/setup installs it; the quick-look "
            "PNGs "
            "stay)" +
                later};
  }
  return {FiguresOutcome::failed,
          "figures: " + script + " failed (" +
              (WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                                 : "killed by signal " + std::to_string(WTERMSIG(status))) +
              ")"};
}

}  // namespace footing::bench::hil
