#include "footing/daemon/command_line.hpp"

#include <vector>

#include "footing/tool/run_tool.hpp"

#ifndef FOOTING_VERSION
#define FOOTING_VERSION "unknown"
#endif

namespace footing::daemon {

void define_options(CLI::App& app, CommandLineOptions& o) {
  tool::set_usage(
      app,
      "usage: footingd --config FILE [--record DIR] [--replay DIR [--speed X]] [--overlay FILE.png]\n"
      "       footingd --check-config FILE\n"
      "       footingd --help | --version");
  app.description(
      "Footing's on-board daemon: reads the laser, tilt unit and camera configured in FILE, classifies the "
      "terrain ahead and publishes labels and a heartbeat on CAN.");
  app.footer(
      "Stops cleanly on SIGINT or SIGTERM (exit status 0). Under systemd (Type=notify) it reports READY=1 "
      "and "
      "STOPPING=1 and feeds the watchdog.\n"
      "Exit status: 0 done, 1 runtime failure (bad configuration, device or I/O error), 2 bad usage.");
  app.set_version_flag("--version", std::string("footingd ") + FOOTING_VERSION, "the version");
  app.add_option("--config", o.config, "run with the configuration FILE (YAML, docs/configuration.md)")
      ->type_name("FILE");
  app.add_option(
         "--check-config", o.check_config,
         "validate FILE and every file it names; print OK or every error with file:line:column and the "
         "key's path; exit 0 or 1")
      ->type_name("FILE");
  app.add_option("--record", o.record_dir,
                 "record the raw sensor streams to DIR (rotating segments, bounded by record.max_bytes; "
                 "docs/file-formats.md)")
      ->type_name("DIR");
  app.add_option(
         "--replay", o.replay_dir,
         "play the recording in DIR through the pipeline instead of the configured devices; exits at its "
         "end")
      ->type_name("DIR");
  app.add_option(
         "--speed", o.speed,
         "replay speed: 1 recorded timing (default), 4 four times faster, 0 as fast as possible (results "
         "do not depend on the speed)")
      ->type_name("X")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option(
         "--overlay", o.overlay_png,
         "at stop, write the last camera image with its terrain labels tinted over it (grass green, sand "
         "yellow, concrete white, metal blue; unlabelled pixels darkened)")
      ->type_name("FILE.png");
}

std::expected<CommandLine, std::string> finish(const CommandLineOptions& o) {
  CommandLine cl;
  if (!o.config.empty() && !o.check_config.empty()) {
    return std::unexpected("only one of --config and --check-config, once");
  }
  cl.record_dir = o.record_dir;
  cl.replay_dir = o.replay_dir;
  cl.overlay_png = o.overlay_png;
  if (o.speed) cl.replay_speed = *o.speed;
  if (!o.check_config.empty()) {
    cl.mode = CommandLine::Mode::check_config;
    cl.config = o.check_config;
    if (!cl.record_dir.empty() || !cl.replay_dir.empty() || !cl.overlay_png.empty()) {
      return std::unexpected("--check-config takes no other options");
    }
    return cl;
  }
  if (o.config.empty()) return std::unexpected("--config FILE is required");
  cl.config = o.config;
  if (!cl.record_dir.empty() && !cl.replay_dir.empty())
    return std::unexpected("--record and --replay exclude each other");
  if (o.speed && cl.replay_dir.empty()) return std::unexpected("--speed applies to --replay only");
  return cl;
}

std::expected<CommandLine, std::string> parse_command_line(std::span<const std::string_view> args) {
  CLI::App app;
  tool::configure_app(app);
  CommandLineOptions o;
  define_options(app, o);
  std::vector<std::string> reversed(args.rbegin(), args.rend());  // CLI11 takes them last first
  try {
    app.parse(reversed);
  } catch (const CLI::CallForHelp&) {
    CommandLine help;
    help.mode = CommandLine::Mode::help;
    return help;
  } catch (const CLI::CallForVersion&) {
    CommandLine version;
    version.mode = CommandLine::Mode::version;
    return version;
  } catch (const CLI::ParseError& e) {
    return std::unexpected(std::string(e.what()));
  }
  return finish(o);
}

}  // namespace footing::daemon
