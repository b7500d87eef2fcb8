#include "mcap_export.hpp"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>

#include "footing/daemon/frame_tree.hpp"

namespace footing::exporter {

namespace fg = footing::foxglove;

namespace {

// logfmt value of `key=` in a footingd log line: bare or "quoted" (no unescaping: the
// quotes' content is shown as written).
std::string_view field(std::string_view line, std::string_view key) {
  std::size_t at = 0;
  while ((at = line.find(key, at)) != std::string_view::npos) {
    if ((at == 0 || line[at - 1] == ' ') && at + key.size() < line.size() && line[at + key.size()] == '=')
      break;
    at += key.size();
  }
  if (at == std::string_view::npos) return {};
  std::size_t v = at + key.size() + 1;
  if (v < line.size() && line[v] == '"') {
    const std::size_t end = line.find('"', v + 1);
    return line.substr(v + 1, end == std::string_view::npos ? std::string_view::npos : end - v - 1);
  }
  const std::size_t end = line.find(' ', v);
  return line.substr(v, end == std::string_view::npos ? std::string_view::npos : end - v);
}

}  // namespace

LogCapture::LogCapture() : fd_(::memfd_create("footing-export-log", MFD_CLOEXEC)) {}

LogCapture::~LogCapture() {
  if (fd_ >= 0) ::close(fd_);
}

void LogCapture::read_new() {
  char buf[4096];
  for (;;) {
    const ssize_t n = ::pread(fd_, buf, sizeof buf, static_cast<off_t>(read_));
    if (n <= 0) break;
    read_ += static_cast<std::size_t>(n);
    pending_.append(buf, static_cast<std::size_t>(n));
  }
}

void McapExport::drain_log() noexcept {
  if (capture_ == nullptr) return;
  const Nanoseconds t = std::max<Nanoseconds>(root_.pipeline_now_ns(0), 0);
  capture_->drain([&](std::string_view line) { on_log_line(line, t); });
}

Result<std::unique_ptr<McapExport>> McapExport::create(fg::McapWriter& writer,
                                                       const daemon::CompositionRoot& root,
                                                       ExportOptions options) {
  std::unique_ptr<McapExport> e(new McapExport(writer, root, options));
  for (std::size_t i = 0; i < fg::kChannelCount; ++i) {
    auto id = writer.add_channel(fg::channel_spec(static_cast<fg::Channel>(i)));
    if (!id) return std::unexpected(id.error());
    e->ids_[i] = *id;
  }
  return e;
}

void McapExport::put(fg::Channel c, Nanoseconds t) noexcept {
  const auto i = static_cast<std::size_t>(c);
  if (writer_.write(ids_[i], std::max<Nanoseconds>(t, 0), json_)) {
    ++counters_.messages[i];
  } else {
    ++counters_.write_refused;
  }
}

void McapExport::write_static_transforms(Nanoseconds t) noexcept {
  const fg::Transform tf[] = {daemon::camera_transform(root_.pipeline()->config(), t)};
  json_.clear();
  fg::encode_frame_transforms(json_, tf);
  put(fg::Channel::transforms, t);
}

void McapExport::on_scan(const LaserScan& scan, const onboard_core::LineResult& line,
                         Nanoseconds t) noexcept {
  const Nanoseconds stamp = scan.host_stamp_ns;
  json_.clear();
  counters_.steps_without_range += fg::encode_laser_scan(json_, scan, fg::kLaserFrame);
  put(fg::Channel::laser_scan, stamp);

  const bool have_points = line.points != nullptr && !line.points->empty();
  std::array<fg::Transform, daemon::kMaxScanTransforms> tf{};
  const std::size_t n = daemon::scan_transforms(*root_.pipeline(), scan, line, tf);
  if (!have_points) ++counters_.scans_without_points;
  json_.clear();
  fg::encode_frame_transforms(json_, std::span<const fg::Transform>(tf.data(), n));
  put(fg::Channel::transforms, stamp);

  if (have_points) {
    json_.clear();
    fg::encode_point_cloud(json_, line.reference_ns, fg::kRobotFrame, *line.points, line.labels, scratch_);
    put(fg::Channel::points, stamp);
  }
  if (t >= next_map_ns_) {
    write_map(t);
    next_map_ns_ = t + options_.map_period_ns;
  }
  if (root_.last_image() != nullptr && t >= next_overlay_ns_) {
    write_overlay(t);
    next_overlay_ns_ = t + options_.overlay_period_ns;
  }
}

void McapExport::on_image(const ImageRgb8& image, Nanoseconds /*t*/) noexcept {
  drain_log();
  auto jpeg = jpeg_.encode(image);
  if (!jpeg) {
    ++counters_.jpeg_failures;
    return;
  }
  json_.clear();
  fg::encode_compressed_image(json_, image.stamp_ns, fg::kCameraFrame, *jpeg, "jpeg");
  put(fg::Channel::camera, image.stamp_ns);
}

void McapExport::write_overlay(Nanoseconds t) noexcept {
  const std::optional<ImageRgb8> overlay = root_.overlay_image();
  if (!overlay) return;
  auto jpeg = jpeg_.encode(*overlay);
  if (!jpeg) {
    ++counters_.jpeg_failures;
    return;
  }
  json_.clear();
  fg::encode_compressed_image(json_, overlay->stamp_ns, fg::kCameraFrame, *jpeg, "jpeg");
  put(fg::Channel::overlay, t);
}

// The map around the robot: the whole window the grid can hold, centred on the robot's
// cell, read cell by cell (labels older than the grid's max age read as unknown).
void McapExport::write_map(Nanoseconds t) noexcept {
  const daemon::MapWindow w = daemon::map_window(*root_.pipeline(), t);
  cells_.assign(w.side * w.side, TerrainClass::unknown);
  confidence_.assign(w.side * w.side, 0);
  daemon::read_map_rows(*root_.pipeline(), w, 0, w.side, cells_, confidence_);
  json_.clear();
  fg::encode_grid(json_, fg::kOdomFrame,
                  {.stamp_ns = t,
                   .origin_x_m = w.origin_x_m,
                   .origin_y_m = w.origin_y_m,
                   .cell_m = w.cell_m,
                   .columns = w.side,
                   .rows = w.side,
                   .terrain = cells_,
                   .confidence_pct = confidence_},
                  scratch_);
  put(fg::Channel::terrain_map, t);
}

void McapExport::on_can_frame(const loco::TxFrame& frame, bool sent) noexcept {
  drain_log();
  if (!sent) ++counters_.can_not_sent;
  const Nanoseconds t = root_.pipeline_now_ns(0);
  json_.clear();
  const std::uint16_t base = root_.pipeline()->config().can_base_id;
  if (!fg::encode_can_frame(json_, t, frame.id, std::span<const std::uint8_t>(frame.data, frame.len), base,
                            sent)) {
    ++counters_.can_undecoded;
  }
  put(fg::Channel::can, t);
}

void McapExport::on_log_line(std::string_view line, Nanoseconds t) noexcept {
  const std::string_view level = field(line, "level");
  const std::string_view site = field(line, "site");
  fg::LogLevel l = fg::LogLevel::unknown;
  if (level == "debug") l = fg::LogLevel::debug;
  if (level == "info") l = fg::LogLevel::info;
  if (level == "warn") l = fg::LogLevel::warning;
  if (level == "error") l = fg::LogLevel::error;
  if (level.empty() || site.empty()) ++counters_.log_lines_unparsed;
  // The message is the line without its host stamp, level and site (t=, level=, site=
  // lead every line footingd writes): they are the Log's stamp (the recording's time),
  // level and name.
  std::string_view text = line;
  for (const std::string_view lead : {"t=", "level=", "site="}) {
    if (!text.starts_with(lead)) break;
    const std::size_t sp = text.find(' ');
    text = sp == std::string_view::npos ? std::string_view{} : text.substr(sp + 1);
  }
  json_.clear();
  fg::encode_log(json_, t, l, text, site.empty() ? std::string_view("footingd") : site);
  put(fg::Channel::log, t);
}

}  // namespace footing::exporter
