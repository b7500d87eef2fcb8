// footingd's command line (CLI11). Pure: no I/O.
#pragma once

#include <expected>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace CLI {
class App;
}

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

// The options as CLI11 parsed them, before the rules that combine them (finish()).
struct CommandLineOptions {
  std::string config, check_config, record_dir, replay_dir, overlay_png;
  std::optional<double> speed;
};

// Adds footingd's options, its synopsis, description and --version to `app`.
void define_options(CLI::App& app, CommandLineOptions& options);

// The rules CLI11 cannot say: one of --config and --check-config, --record and --replay
// exclude each other, --speed needs --replay. The error says which rule.
std::expected<CommandLine, std::string> finish(const CommandLineOptions& options);

// The whole parse, for tests: args excludes argv[0]; --help and --version give their
// modes, a usage error its message (CLI11's, or finish()'s).
std::expected<CommandLine, std::string> parse_command_line(std::span<const std::string_view> args);

}  // namespace footing::daemon
