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
#include <vector>

#include "footing/bench/hil/report.hpp"

extern char** environ;

#ifndef FOOTING_REPORT_FIGURES_SCRIPT
#define FOOTING_REPORT_FIGURES_SCRIPT "bench/hil/tools/report_figures.py"
#endif

#ifndef FOOTING_OBJECT_METRICS_SCRIPT
#define FOOTING_OBJECT_METRICS_SCRIPT "bench/objects/object_metrics.py"
#endif

namespace footing::bench::hil {

const char* default_figures_script() noexcept {
  return FOOTING_REPORT_FIGURES_SCRIPT;
}

const char* default_object_metrics_script() noexcept {
  return FOOTING_OBJECT_METRICS_SCRIPT;
}

std::string run_python(const std::string& python, std::vector<std::string> args, int& status) {
  args.insert(args.begin(), python);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  if (const int e = ::posix_spawn(&pid, python.c_str(), nullptr, nullptr, argv.data(), environ); e != 0) {
    return "cannot run " + python + ": " + std::strerror(e);
  }
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return std::string("waitpid: ") + std::strerror(errno);
  }
  return "";
}

std::string exit_description(int status) {
  return WIFEXITED(status) ? "exit status " + std::to_string(WEXITSTATUS(status))
                           : "killed by signal " + std::to_string(WTERMSIG(status));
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
  int status = 0;
  if (auto e = run_python(python, {script, dir}, status); !e.empty())
    return {FiguresOutcome::failed, "figures: " + e};
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
    return {FiguresOutcome::rendered, ""};  // the script said what it wrote
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3) {
    return {FiguresOutcome::no_matplotlib,
            "figures skipped: python3-matplotlib is not installed (scripts/setup installs it; the quick-look "
            "PNGs "
            "stay)" +
                later};
  }
  return {FiguresOutcome::failed, "figures: " + script + " failed (" + exit_description(status) + ")"};
}

}  // namespace footing::bench::hil
