// footingd's command line. Pure: no I/O.
#pragma once

#include <expected>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>

namespace footing::daemon {

struct CommandLine {
  enum class Mode { run, check_config, help, version };
  Mode mode = Mode::run;
  std::filesystem::path config;       // --config FILE or --check-config FILE
  std::filesystem::path record_dir;   // --record DIR (overrides record.dir)
  std::filesystem::path replay_dir;   // --replay DIR
  std::filesystem::path overlay_png;  // --overlay FILE: the last image with its labels, at stop
  double replay_speed = 1.0;          // --speed X (0: as fast as possible)
};

// args excludes argv[0]. The error names the offending argument.
std::expected<CommandLine, std::string> parse_command_line(std::span<const std::string_view> args);

std::string_view usage() noexcept;

}  // namespace footing::daemon
