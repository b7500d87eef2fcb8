#include "footing/daemon/command_line.hpp"

#include <charconv>
#include <cmath>

namespace footing::daemon {

std::string_view usage() noexcept {
  return R"(usage: footingd --config FILE [--record DIR] [--replay DIR [--speed X]] [--overlay FILE.png]
       footingd --check-config FILE
       footingd --help | --version

Footing's on-board daemon: reads the laser, tilt unit and camera configured in FILE,
classifies the terrain ahead and publishes labels and a heartbeat on CAN.

  --config FILE        run with the configuration FILE (YAML, docs/configuration.md)
  --check-config FILE  validate FILE and every file it names; print OK or every error
                       with file:line:column and the key's path; exit 0 or 1
  --record DIR         record the raw sensor streams to DIR (rotating segments, bounded
                       by record.max_bytes; docs/file-formats.md)
  --replay DIR         play the recording in DIR through the pipeline instead of the
                       configured devices; exits at its end
  --speed X            replay speed: 1 recorded timing (default), 4 four times faster,
                       0 as fast as possible (results do not depend on the speed)
  --overlay FILE.png   at stop, write the last camera image with its terrain labels
                       tinted over it (grass green, sand yellow, concrete white,
                       metal blue; unlabelled pixels darkened)
  --help               this text
  --version            the version

Stops cleanly on SIGINT or SIGTERM (exit status 0). Under systemd (Type=notify) it
reports READY=1 and STOPPING=1 and feeds the watchdog.
)";
}

std::expected<CommandLine, std::string> parse_command_line(std::span<const std::string_view> args) {
  CommandLine cl;
  bool have_config = false, have_check = false, have_speed = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    auto value = [&](std::string_view name) -> std::expected<std::string_view, std::string> {
      if (i + 1 >= args.size() || args[i + 1].empty())
        return std::unexpected(std::string(name) + " needs a value");
      return args[++i];
    };
    if (a == "--help" || a == "-h") {
      cl.mode = CommandLine::Mode::help;
      return cl;
    }
    if (a == "--version") {
      cl.mode = CommandLine::Mode::version;
      return cl;
    }
    if (a == "--config" || a == "--check-config") {
      auto v = value(a);
      if (!v) return std::unexpected(v.error());
      if (have_config || have_check) return std::unexpected("only one of --config and --check-config, once");
      (a == "--config" ? have_config : have_check) = true;
      cl.config = *v;
    } else if (a == "--record") {
      auto v = value(a);
      if (!v) return std::unexpected(v.error());
      cl.record_dir = *v;
    } else if (a == "--overlay") {
      auto v = value(a);
      if (!v) return std::unexpected(v.error());
      cl.overlay_png = *v;
    } else if (a == "--replay") {
      auto v = value(a);
      if (!v) return std::unexpected(v.error());
      cl.replay_dir = *v;
    } else if (a == "--speed") {
      auto v = value(a);
      if (!v) return std::unexpected(v.error());
      double s = 0.0;
      const auto r = std::from_chars(v->data(), v->data() + v->size(), s);
      if (r.ec != std::errc{} || r.ptr != v->data() + v->size() || !std::isfinite(s) || s < 0.0 ||
          s > 1000.0) {
        return std::unexpected("--speed: \"" + std::string(*v) + "\" is not a number in [0, 1000]");
      }
      cl.replay_speed = s;
      have_speed = true;
    } else {
      return std::unexpected("unknown argument \"" + std::string(a) + "\"");
    }
  }
  if (have_check) {
    cl.mode = CommandLine::Mode::check_config;
    if (!cl.record_dir.empty() || !cl.replay_dir.empty() || !cl.overlay_png.empty()) {
      return std::unexpected("--check-config takes no other options");
    }
    return cl;
  }
  if (!have_config) return std::unexpected("--config FILE is required");
  if (!cl.record_dir.empty() && !cl.replay_dir.empty())
    return std::unexpected("--record and --replay exclude each other");
  if (have_speed && cl.replay_dir.empty()) return std::unexpected("--speed applies to --replay only");
  return cl;
}

}  // namespace footing::daemon
