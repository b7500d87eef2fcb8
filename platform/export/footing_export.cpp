// footing-export: a recording (footingd --record) as an MCAP file a viewer opens
// (Foxglove: "Open local file"). The recording is replayed through the terrain
// pipeline exactly as `footingd --config CONFIG --replay RECORDING --speed 0` would
// (same reader, same driver and decoders, same pipeline), and what the loop makes is
// written as Foxglove messages: docs/visualisation.md lists the channels.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <string>
#include <string_view>

#include "footing/daemon/composition_root.hpp"
#include "footing/foxglove/mcap_writer.hpp"
#include "footing/platform/config.hpp"
#include "footing/platform/log.hpp"
#include "footing/platform/monotonic_clock.hpp"
#include "footing/tool/run_tool.hpp"
#include "mcap_export.hpp"

namespace {

using namespace footing;
namespace fg = footing::foxglove;

struct Options {
  std::filesystem::path recording;
  std::filesystem::path mcap;
  std::filesystem::path config;
  double map_hz = 1.0;
  double overlay_hz = 2.0;
  int jpeg_quality = 85;
  std::size_t chunk_kib = 1024;
};

int run(const Options& o) {
  auto cfg = platform::load_config_file(o.config);
  if (!cfg) {
    for (const auto& e : cfg.error())
      std::fprintf(stderr, "footing-export: %s\n", platform::format(e).c_str());
    return tool::kExitFailure;
  }
  // The export sends nothing anywhere: the pipeline's frames go to a simulated bus, and
  // nothing is recorded.
  cfg->can.backend = platform::Backend::sim;
  cfg->record.dir.clear();

  exporter::LogCapture capture;
  if (capture.fd() < 0) {
    std::fprintf(stderr, "footing-export: cannot create the log buffer (memfd_create)\n");
    return tool::kExitFailure;
  }
  platform::MonotonicClock clock;
  platform::Logger log(clock, {.level = cfg->logging.level,
                               .sink = platform::LogSink::stderr_sink,
                               .rate_limit_per_s = cfg->logging.rate_limit_per_s,
                               .burst = cfg->logging.burst,
                               .stderr_fd = capture.fd()});
  const auto wall0 = std::chrono::steady_clock::now();
  auto root = daemon::CompositionRoot::build(*cfg, clock, log,
                                             {.replay_dir = o.recording,
                                              .replay_speed = 0.0,
                                              .config_name = o.config.string(),
                                              .devices = daemon::Devices::pipeline});
  // Whatever footingd said while starting is shown as it is, and goes into the file.
  auto echo = [](std::string_view line) {
    std::fprintf(stderr, "  %.*s\n", static_cast<int>(line.size()), line.data());
  };
  if (!root) {
    std::fprintf(stderr, "footing-export: %s: cannot replay (%s):\n", o.recording.c_str(),
                 std::string(to_string(root.error())).c_str());
    capture.drain(echo);
    return tool::kExitFailure;
  }

  auto sink = fg::FileSink::create(o.mcap);
  if (!sink) {
    std::fprintf(stderr, "footing-export: %s: cannot create the file\n", o.mcap.c_str());
    return tool::kExitFailure;
  }
  auto writer = fg::McapWriter::start(
      **sink, {.chunk_bytes = o.chunk_kib * 1024, .profile = "", .library = "footing-export"});
  if (!writer) {
    std::fprintf(stderr, "footing-export: %s: write failed\n", o.mcap.c_str());
    return tool::kExitFailure;
  }
  auto exporter =
      exporter::McapExport::create(**writer, **root,
                                   {.map_period_ns = static_cast<Nanoseconds>(1e9 / o.map_hz),
                                    .overlay_period_ns = static_cast<Nanoseconds>(1e9 / o.overlay_hz),
                                    .jpeg_quality = o.jpeg_quality});
  if (!exporter) {
    std::fprintf(stderr, "footing-export: %s: write failed\n", o.mcap.c_str());
    return tool::kExitFailure;
  }
  (*exporter)->capture_log(&capture);  // lines are read at every event, stamped with the replay's time
  (*root)->set_observer(exporter->get());
  Nanoseconds first_ns = -1;
  auto to_log = [&](std::string_view line) {
    (*exporter)->on_log_line(line, std::max<Nanoseconds>((*root)->pipeline_now_ns(0), 0));
  };

  while (!(*root)->replay_finished()) {
    (*root)->run_cycle(clock.now_ns());
    const Nanoseconds t = (*root)->pipeline_now_ns(0);
    if (first_ns < 0 && t > 0) {
      first_ns = t;
      (*exporter)->write_static_transforms(t);
    }
    capture.drain(to_log);
  }
  (*root)->stop_devices();
  // As footingd --replay decides its exit status: nothing good read, or something refused.
  const bool whole = !(*root)->replay()->damaged() && (*root)->replay()->counters().records > 0;
  capture.drain(to_log);
  (*root)->set_observer(nullptr);
  const auto finished = (*writer)->finish();
  const auto closed = (*sink)->close();
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  if (!finished || !closed) {
    std::fprintf(stderr, "footing-export: %s: write failed (%llu write errors)\n", o.mcap.c_str(),
                 static_cast<unsigned long long>((*writer)->counters().write_errors));
    return tool::kExitFailure;
  }

  // The report: what was written, per channel, and everything that was not.
  const auto& c = (*exporter)->counters();
  const auto& r = (*root)->replay()->counters();
  const auto rc = (*root)->replay()->reader().counters();
  std::error_code ec;
  const auto bytes = std::filesystem::file_size(o.mcap, ec);
  std::printf("footing-export: %s -> %s: %llu messages, %llu chunks, %llu bytes, %.2f s\n",
              o.recording.c_str(), o.mcap.c_str(),
              static_cast<unsigned long long>((*writer)->counters().messages),
              static_cast<unsigned long long>((*writer)->counters().chunks),
              static_cast<unsigned long long>(bytes), wall_s);
  for (std::size_t i = 0; i < fg::kChannelCount; ++i) {
    const auto& spec = fg::channel_spec(static_cast<fg::Channel>(i));
    std::printf("  %-18s %-26s %llu\n", std::string(spec.topic).c_str(),
                std::string(spec.schema.name).c_str(), static_cast<unsigned long long>(c.messages[i]));
  }
  std::printf(
      "  records read %llu (scip_bytes %llu, camera_frame %llu, gpio_event %llu, tilt_event %llu, can_rx "
      "%llu, other %llu)\n",
      static_cast<unsigned long long>(r.records), static_cast<unsigned long long>(r.by_stream[1]),
      static_cast<unsigned long long>(r.by_stream[2]), static_cast<unsigned long long>(r.by_stream[3]),
      static_cast<unsigned long long>(r.by_stream[4]), static_cast<unsigned long long>(r.by_stream[5]),
      static_cast<unsigned long long>(r.by_stream[0]));
  // Not exported, counted: tilt_event and can_rx records are kept for analysis and not
  // replayed (docs/file-formats.md), so they are not in the file either.
  struct Skip {
    const char* what;
    std::uint64_t n;
  };
  std::uint64_t refused = 0;
  for (auto v : r.refused) refused += v;
  const Skip skips[] = {
      {"records refused by the reader (CRC, oversize, stamp)", rc.corrupt},
      {"bad segment files", rc.bad_segments},
      {"truncated segments", rc.truncated},
      {"records refused by the replay (content; footingd's replay.refused lines)", refused},
      {"tilt_event records (not replayed)", r.by_stream[4]},
      {"can_rx records (not replayed)", r.by_stream[5]},
      {"scans the driver could not hand on", (*root)->replay()->scans_dropped()},
      {"scans without placed points (no cloud)", c.scans_without_points},
      {"laser steps without a range (written as 0 m)", c.steps_without_range},
      {"images libturbojpeg refused", c.jpeg_failures},
      {"messages the MCAP writer refused", c.write_refused},
      {"CAN frames that did not decode", c.can_undecoded},
      {"CAN frames the bus refused", c.can_not_sent},
      {"log lines without level/site", c.log_lines_unparsed},
  };
  for (const Skip& s : skips) {
    if (s.n != 0)
      std::printf("  not exported / partial: %s: %llu\n", s.what, static_cast<unsigned long long>(s.n));
  }
  if (!whole) {
    std::fprintf(stderr, "footing-export: %s: the recording is damaged or empty; what was good is in %s\n",
                 o.recording.c_str(), o.mcap.c_str());
    return tool::kExitFailure;
  }
  return tool::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return tool::run_tool(
      argc, argv, "footing-export",
      "Writes a footingd recording as an MCAP file for Foxglove (camera, labelled overlay, laser scans, "
      "labelled "
      "points, terrain map, transforms, CAN frames decoded, log), replaying it through the terrain pipeline "
      "as "
      "`footingd --config CONFIG --replay RECORDING --speed 0` does. docs/visualisation.md.",
      [&](CLI::App& app) {
        app.add_option("recording", o.recording, "recording directory (footingd --record)")
            ->required()
            ->check(CLI::ExistingDirectory);
        app.add_option("--mcap", o.mcap, "the MCAP file to write (replaced if it exists)")->required();
        app.add_option("--config", o.config, "footingd configuration the recording is replayed with")
            ->required()
            ->check(CLI::ExistingFile);
        app.add_option("--map-hz", o.map_hz, "terrain maps per second of recorded time")
            ->capture_default_str()
            ->check(CLI::Range(0.01, 100.0));
        app.add_option("--overlay-hz", o.overlay_hz, "labelled overlays per second of recorded time")
            ->capture_default_str()
            ->check(CLI::Range(0.01, 100.0));
        app.add_option("--jpeg-quality", o.jpeg_quality, "JPEG quality of the camera images")
            ->capture_default_str()
            ->check(CLI::Range(1, 100));
        app.add_option("--chunk-kib", o.chunk_kib, "MCAP chunk size in KiB")
            ->capture_default_str()
            ->check(CLI::Range(1, 65536));
      },
      [&] { return run(o); });
}
