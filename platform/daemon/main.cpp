// footingd: Footing's on-board daemon. See `footingd --help` and docs/daemon.md.
#include <cstdio>
#include <string>
#include <string_view>
#include <vector>

#include "footing/daemon/command_line.hpp"
#include "footing/daemon/composition_root.hpp"
#include "footing/daemon/startup_inputs.hpp"
#include "footing/platform/config.hpp"
#include "footing/platform/log.hpp"
#include "footing/platform/monotonic_clock.hpp"
#include "footing/platform/realtime.hpp"
#include "footing/platform/realtime_signals.hpp"
#include "footing/platform/sd_notify.hpp"
#include "footing/tool/run_tool.hpp"

#ifndef FOOTING_VERSION
#define FOOTING_VERSION "unknown"
#endif

namespace {

using namespace footing;
using platform::LogLevel;

int check_config(const daemon::CommandLine& cl) {
  auto cfg = platform::load_config_file(cl.config);
  if (cfg) {
    // What start-up loads from the files the configuration names, with start-up's code.
    platform::MonotonicClock clock;
    if (auto in = daemon::load_startup_inputs(*cfg, clock.now_ns()); !in) {
      std::fprintf(stderr, "%s: %s\n%s: 1 error\n", cl.config.c_str(), in.error().message.c_str(),
                   cl.config.c_str());
      return 1;
    }
    std::printf("%s: OK\n", cl.config.c_str());
    return 0;
  }
  for (const auto& e : cfg.error()) std::fprintf(stderr, "%s\n", platform::format(e).c_str());
  std::fprintf(stderr, "%s: %zu error%s\n", cl.config.c_str(), cfg.error().size(),
               cfg.error().size() == 1 ? "" : "s");
  return 1;
}

// Real-time set-up for the process and the loop thread; the acquisition threads apply
// their own entries when they start. Refusals stop the start: the configuration asked.
bool setup_realtime(const platform::RealtimeConfig& rt, platform::Logger& log) {
  if (!rt.enabled) return true;
  if (rt.lock_memory) {
    if (auto r = platform::lock_process_memory(); !r) {
      FOOTING_LOG(log, LogLevel::error, "realtime.mlock", r.error().message);
      return false;
    }
  }
  if (auto r = platform::apply_thread_realtime(rt.pipeline); !r) {
    FOOTING_LOG(log, LogLevel::error, "realtime.pipeline", r.error().message);
    return false;
  }
  FOOTING_LOG(log, LogLevel::info, "realtime.ok", "real-time scheduling set",
              {"priority", rt.pipeline.priority}, {"cpu", rt.pipeline.cpu}, {"mlock", rt.lock_memory});
  return true;
}

int run(const daemon::CommandLine& cl) {
  auto cfg = platform::load_config_file(cl.config);
  if (!cfg) {
    for (const auto& e : cfg.error()) std::fprintf(stderr, "footingd: %s\n", platform::format(e).c_str());
    return 1;
  }
  // Before any thread starts, so every thread inherits the blocked signals.
  auto stop = platform::StopSignals::install();
  if (!stop) {
    std::fprintf(stderr, "footingd: cannot set up signal handling\n");
    return 1;
  }
  platform::MonotonicClock clock;
  platform::Logger log(clock, {.level = cfg->logging.level,
                               .sink = cfg->logging.sink,
                               .rate_limit_per_s = cfg->logging.rate_limit_per_s,
                               .burst = cfg->logging.burst});
  FOOTING_LOG(log, LogLevel::info, "daemon.start", "footingd starting", {"version", FOOTING_VERSION},
              {"config", cl.config.c_str()});
  if (!setup_realtime(cfg->realtime, log)) return 1;
  platform::SdNotifier notify = platform::SdNotifier::from_environment();
  auto root = daemon::CompositionRoot::build(
      *cfg, clock, log,
      {.record_dir = cl.record_dir,
       .replay_dir = cl.replay_dir,
       .replay_speed = cl.replay_speed,
       .config_name = cl.config.string(),
       .devices = cl.replay_dir.empty() ? daemon::Devices::live : daemon::Devices::pipeline,
       .overlay_png = cl.overlay_png});
  if (!root) {
    FOOTING_LOG(log, LogLevel::error, "daemon.build", "start-up failed", {"error", to_string(root.error())});
    return 1;
  }
  return (*root)->run(**stop, notify);
}

}  // namespace

int main(int argc, char** argv) {
  daemon::CommandLineOptions options;
  return tool::run_tool(
      argc, argv, "footingd", "", [&](CLI::App& app) { daemon::define_options(app, options); },
      [&] {
        auto cl = daemon::finish(options);
        if (!cl) throw tool::UsageError(cl.error());
        return cl->mode == daemon::CommandLine::Mode::check_config ? check_config(*cl) : run(*cl);
      });
}
