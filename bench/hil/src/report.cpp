#include "footing/bench/hil/report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string_view>
#include <utility>

#include "footing/bench/hil/map_report.hpp"
#include "footing/core/bitmap_font.hpp"
#include "footing/core/terrain_legend.hpp"
#include "footing/core/terrain_palette.hpp"
#include "footing/platform/image_io.hpp"
#include "summary.hpp"

namespace footing::bench::hil {
namespace {

void fill_rect(ImageRgb8& img, int x0, int y0, int x1, int y1, std::array<std::uint8_t, 3> c) {
  for (int y = std::max(0, y0); y < std::min(img.height, y1); ++y) {
    for (int x = std::max(0, x0); x < std::min(img.width, x1); ++x)
      std::copy(c.begin(), c.end(), img.pixel(x, y));
  }
}

// The bird's-eye layers as 16-bit PGMs of TerrainClass values (the format of
// footing-render --label-ids), their row in birdseye.csv, and the quick-look picture:
// the map (left) and the truth (right), unknown grey.
Detailed<void> write_birdseye(const ScenarioResult& r, const std::string& dir, std::ofstream& index) {
  const BirdseyeLayers& b = r.birdseye;
  const auto path = [&](const std::string& name) { return (std::filesystem::path(dir) / name).string(); };
  const std::string map_file = "birdseye_" + r.scenario + "_map.pgm",
                    truth_file = "birdseye_" + r.scenario + "_truth.pgm";
  for (const auto& [file, layer] : {std::pair{map_file, &b.map}, std::pair{truth_file, &b.truth}}) {
    platform::ImageU16 pgm{b.width, b.height, {}};
    pgm.data.reserve(layer->size());
    for (const TerrainClass c : *layer) pgm.data.push_back(static_cast<std::uint16_t>(c));
    if (auto w = platform::write_pgm16(path(file), pgm); !w) return w;
  }
  char row[256];
  std::snprintf(row, sizeof row, "%s,%s,%s,%d,%d,%.4f,%.4f,%.4f\n", r.scenario.c_str(), map_file.c_str(),
                truth_file.c_str(), b.width, b.height, b.cell_m, b.forward_min_m, b.left_max_m);
  index << row;
  constexpr int kGap = 4;
  constexpr std::array<std::uint8_t, 3> kUnknown = {60, 60, 60};
  constexpr Rgb8 kUnknownGrey{60, 60, 60};
  ImageRgb8 img;
  img.resize(2 * b.width + kGap, b.height);
  for (int y = 0; y < b.height; ++y) {
    for (int x = 0; x < b.width; ++x) {
      const auto i =
          static_cast<std::size_t>(y) * static_cast<std::size_t>(b.width) + static_cast<std::size_t>(x);
      const auto cl = class_colour(b.map[i], kUnknown), ct = class_colour(b.truth[i], kUnknown);
      std::copy(cl.begin(), cl.end(), img.pixel(x, y));
      std::copy(ct.begin(), ct.end(), img.pixel(b.width + kGap + x, y));
    }
  }
  const std::string title = r.scenario + ": map (left), truth (right)";
  return platform::write_png(path("birdseye_" + r.scenario + ".png"),
                             frame_terrain_picture(img, LegendFrame{.title = title,
                                                                    .unknown_colour = kUnknownGrey,
                                                                    .unknown_label = "no label",
                                                                    .px_per_m = 1.0 / b.cell_m,
                                                                    .note = {}}));
}

// "weakest class: metal (P 0.14, R 0.36, F1 0.20)" or "weakest class: none" (no class present).
std::string weakest_text(const ComboResult& c) {
  const auto w = weakest_class(c);
  if (!w) return "weakest class: none";
  const ClassQuality q = class_quality(c, *w);
  char buf[128];
  std::snprintf(buf, sizeof buf, "weakest class %s (precision %.2f, recall %.2f, F1 %.2f)",
                std::string(to_string(*w)).c_str(), q.precision, q.recall, q.f1);
  return buf;
}

// The scenario's summary line on classes: Color + likelihood (the batch Algorithm 1 the
// issue scores) when it was run, and the streaming labels.
std::string weakest_summary(const ScenarioResult& r) {
  std::string out;
  for (const auto& c : r.combos) {
    if (c.segmenter == pipeline::SegmenterKind::color && c.classifier == BenchClassifier::likelihood) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "color + likelihood: macro-F1 %.3f, ", macro_f1(c));
      out += buf + weakest_text(c) + "; ";
    }
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, "streaming: macro-F1 %.3f, ", macro_f1(r.streaming));
  return out + buf + weakest_text(r.streaming) + ".";
}

// Per class precision / recall / F1 of every combination and of the streaming labels;
// "-" for a class neither in the truth nor in the labels.
void write_class_table(std::ofstream& md, const ScenarioResult& r) {
  md << "\nPer class, precision / recall / F1:\n\n| segmenter | classifier | accuracy | macro-F1 |";
  for (const auto m : kMaterials) md << ' ' << to_string(m) << " |";
  md << "\n|---|---|---|---|";
  for (std::size_t i = 0; i < kMaterials.size(); ++i) md << "---|";
  md << '\n';
  const auto row = [&](const std::string& seg, const std::string& cls, const ComboResult& c) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "| %s | %s | %.1f %% | %.3f |", seg.c_str(), cls.c_str(), 100.0 * c.accuracy(),
                  macro_f1(c));
    md << buf;
    for (const auto m : kMaterials) {
      const ClassQuality q = class_quality(c, m);
      if (q.present) {
        std::snprintf(buf, sizeof buf, " %.2f / %.2f / %.2f |", q.precision, q.recall, q.f1);
      } else {
        std::snprintf(buf, sizeof buf, " - |");
      }
      md << buf;
    }
    md << '\n';
  };
  for (const auto& c : r.combos) row(to_string(c.segmenter), to_string(c.classifier), c);
  row("color", "streaming-likelihood", r.streaming);
}

// One ",%.4f" per material (index = TerrainClass), empty where the class has no density.
void write_log_densities(std::ostream& out, const std::array<float, kTerrainClassCount>& log_density) {
  for (const auto m : kMaterials) {
    const float v = log_density[static_cast<std::size_t>(m)];
    if (std::isfinite(v)) {
      char buf[32];
      std::snprintf(buf, sizeof buf, ",%.4f", static_cast<double>(v));
      out << buf;
    } else {
      out << ",";
    }
  }
}

// segments_<s>.csv (docs/file-formats.md, "Bench segment records").
Detailed<void> write_segments(const std::string& file, const ScenarioResult& r) {
  std::ofstream out(file);
  out << "sweep,segment,points";
  for (const auto m : kMaterials) out << ",truth_" << to_string(m);
  out << ",truth_unknown,label,best,margin_nats,pure_label,mean_range_m,min_range_m,max_range_m";
  for (const auto m : kMaterials) out << ",mean_log_density_" << to_string(m);
  out << '\n';
  for (const SegmentRecord& s : r.segments) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%u,%u,%u", s.sweep, s.segment, s.points);
    out << buf;
    for (const auto m : kMaterials) out << ',' << s.truth[static_cast<std::size_t>(m)];
    out << ',' << s.truth[0] << ',' << to_string(s.label) << ',' << to_string(s.best);
    std::snprintf(buf, sizeof buf, ",%.3f,%s,%.3f,%.3f,%.3f", static_cast<double>(s.margin_nats),
                  std::string(to_string(s.pure_label)).c_str(), static_cast<double>(s.mean_range_m),
                  static_cast<double>(s.min_range_m), static_cast<double>(s.max_range_m));
    out << buf;
    write_log_densities(out, s.mean_log_density);
    out << '\n';
  }
  if (!out) return fail(Error::io_error, file + ": write failed");
  return {};
}

// segment_points_<s>.csv (docs/file-formats.md, "Bench segment records").
Detailed<void> write_segment_points(const std::string& file, const ScenarioResult& r) {
  std::ofstream out(file);
  out << "record,truth,range_m";
  for (const auto m : kMaterials) out << ",log_density_" << to_string(m);
  out << '\n';
  for (const auto& p : r.segment_points) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "%u,%s,%.3f", p.record, std::string(to_string(p.truth)).c_str(),
                  static_cast<double>(p.range_m));
    out << buf;
    write_log_densities(out, p.log_density);
    out << '\n';
  }
  if (!out) return fail(Error::io_error, file + ": write failed");
  return {};
}

}  // namespace

std::array<std::uint8_t, 3> class_colour(TerrainClass c,
                                         std::array<std::uint8_t, 3> unknown_colour) noexcept {
  if (c == TerrainClass::unknown) return unknown_colour;
  const Rgb8 rgb = terrain_colour(c);
  return {rgb.r, rgb.g, rgb.b};
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(p / 100.0 * static_cast<double>(v.size())));
  return v[std::min(v.size() - 1, rank == 0 ? 0 : rank - 1)];
}

SegmentSizeSummary segment_size_summary(const ComboResult& r) {
  SegmentSizeSummary z;
  if (r.segment_sizes.empty() || r.sweeps == 0) return z;
  std::vector<std::uint32_t> sizes = r.segment_sizes;
  std::sort(sizes.begin(), sizes.end());
  const std::size_t k = sizes.size();
  z.per_sweep = static_cast<double>(k) / static_cast<double>(r.sweeps);
  z.median = k % 2 == 1 ? sizes[k / 2] : 0.5 * (sizes[k / 2 - 1] + sizes[k / 2]);
  std::uint64_t total = 0;
  for (const std::uint32_t s : sizes) total += s;
  std::uint64_t run = 0;
  for (const std::uint32_t s : sizes) {
    run += s;
    if (2 * run >= total) {
      z.point_median = s;
      break;
    }
  }
  return z;
}

Detailed<void> write_report(const std::string& dir, const std::vector<ScenarioResult>& results,
                            const BenchOptions& options) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    return fail(Error::io_error, dir + ": " + ec.message());
  }
  const auto path = [&](const std::string& name) { return (std::filesystem::path(dir) / name).string(); };

  // metrics.csv
  std::ofstream csv(path("metrics.csv"));
  // New columns go at the end (scripts read them by name).
  csv << "scenario,segmenter,classifier,accuracy,points,unknown";
  for (const auto m : kMaterials) {
    csv << ",precision_" << to_string(m) << ",recall_" << to_string(m);
  }
  csv << ",latency_p50_ms,latency_p95_ms,latency_p99_ms,latency_max_ms,macro_f1";
  for (const auto m : kMaterials) csv << ",f1_" << to_string(m);
  csv << ",sweeps,segments_per_sweep,segment_median_points,segment_point_median_points";
  csv << '\n';
  auto row = [&](const ScenarioResult& r, const std::string& latency, const std::string& seg,
                 const std::string& cls, const ComboResult& c) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.4f", c.accuracy());
    csv << r.scenario << ',' << seg << ',' << cls << ',' << buf << ',' << c.points << ',' << c.unknown;
    for (const auto m : kMaterials) {
      const ClassQuality q = class_quality(c, m);
      std::snprintf(buf, sizeof buf, ",%.4f,%.4f", q.precision, q.recall);
      csv << buf;
    }
    std::snprintf(buf, sizeof buf, ",%.4f", macro_f1(c));
    csv << latency << buf;
    for (const auto m : kMaterials) {
      std::snprintf(buf, sizeof buf, ",%.4f", class_quality(c, m).f1);
      csv << buf;
    }
    const SegmentSizeSummary z = segment_size_summary(c);
    if (c.sweeps > 0) {
      std::snprintf(buf, sizeof buf, ",%u,%.1f,%.1f,%.1f", c.sweeps, z.per_sweep, z.median, z.point_median);
      csv << buf;
    } else {
      csv << ",0,,,";
    }
    csv << '\n';
  };
  for (const auto& r : results) {
    // One latency sample per scenario (the on-board pipeline's), the same on every row.
    char lat[96];
    std::snprintf(lat, sizeof lat, ",%.3f,%.3f,%.3f,%.3f", percentile(r.latency_ms, 50),
                  percentile(r.latency_ms, 95), percentile(r.latency_ms, 99), percentile(r.latency_ms, 100));
    for (const auto& c : r.combos) row(r, lat, to_string(c.segmenter), to_string(c.classifier), c);
    row(r, lat, "color", "streaming-likelihood", r.streaming);
  }
  if (!csv) {
    return fail(Error::io_error, path("metrics.csv") + ": write failed");
  }

  // confusion.csv: every combination's points by true class and label.
  {
    std::ofstream cf(path("confusion.csv"));
    cf << "scenario,segmenter,classifier,truth";
    for (std::size_t l = 0; l < kTerrainClassCount; ++l) cf << ",label_" << to_string(static_cast<TerrainClass>(l));
    cf << '\n';
    const auto rows = [&](const ScenarioResult& r, const char* seg, const char* cls, const ComboResult& c) {
      for (const auto m : kMaterials) {
        cf << r.scenario << ',' << seg << ',' << cls << ',' << to_string(m);
        for (const std::uint64_t v : c.confusion[static_cast<std::size_t>(m)]) cf << ',' << v;
        cf << '\n';
      }
    };
    for (const auto& r : results) {
      for (const auto& c : r.combos) rows(r, to_string(c.segmenter), to_string(c.classifier), c);
      rows(r, "color", "streaming-likelihood", r.streaming);
    }
    if (!cf) return fail(Error::io_error, path("confusion.csv") + ": write failed");
  }

  // table.md
  std::ofstream md(path("table.md"));
  md << "# Per-point accuracy, every segmenter by every classifier\n\n"
     << "Batch Algorithm 1 on each tilt sweep (points labelled unknown count as wrong). Each\n"
     << "scenario's summary line also gives the on-board streaming pipeline's accuracy (Color, "
        "likelihood).\n\n"
     << "chart.png shows the same numbers: one block per scenario in the order below, one group\n"
     << "per segmenter (in the table's row order), one bar per classifier (in column order:\n"
     << "grey, blue, orange, green); grid lines every 10 %, the red line at 90 %.\n";
  for (const auto& r : results) {
    char buf[160];
    std::snprintf(
        buf, sizeof buf,
        "\n## %s\n\n%llu scans, %llu sweeps, %.1f s simulated in %.1f s; streaming accuracy %.1f %%\n\n",
        r.scenario.c_str(), static_cast<unsigned long long>(r.scans),
        static_cast<unsigned long long>(r.sweeps), r.simulated_s, r.wall_s, 100.0 * r.streaming.accuracy());
    md << buf << weakest_summary(r) << "\n\n| segmenter |";
    for (const auto c : options.classifiers) md << ' ' << to_string(c) << " |";
    md << "\n|---|";
    for (std::size_t i = 0; i < options.classifiers.size(); ++i) md << "---|";
    md << '\n';
    for (const auto s : options.segmenters) {
      md << "| " << to_string(s) << " |";
      for (const auto& c : r.combos) {
        if (c.segmenter != s) continue;
        std::snprintf(buf, sizeof buf, " %.1f %% |", 100.0 * c.accuracy());
        md << buf;
      }
      md << '\n';
    }
    write_class_table(md, r);
  }
  write_map_section(md, results);
  if (auto w = write_map_report(dir, results); !w) return w;

  // chart.png: per scenario a block; per segmenter a group; per classifier a bar.
  {
    const int bar_w = 10, gap = 6, group_gap = 14, h = 200, pad = 20;
    const std::array<std::array<std::uint8_t, 3>, 4> bar_colours = {
        std::array<std::uint8_t, 3>{120, 120, 120}, {70, 130, 200}, {230, 150, 40}, {40, 170, 90}};
    const int group_w = static_cast<int>(options.classifiers.size()) * (bar_w + 1) + group_gap;
    const int block_w = static_cast<int>(options.segmenters.size()) * group_w + gap * 2;
    ImageRgb8 chart;
    chart.resize(std::max(1, static_cast<int>(results.size())) * block_w + 2 * pad, h + 2 * pad + 12);
    fill_rect(chart, 0, 0, chart.width, chart.height, {255, 255, 255});
    for (int t = 0; t <= 10; ++t) {  // 10 % grid lines
      const int y = pad + h - t * h / 10;
      fill_rect(
          chart, pad - 4, y, chart.width - pad, y + 1,
          t == 9 ? std::array<std::uint8_t, 3>{200, 60, 60} : std::array<std::uint8_t, 3>{225, 225, 225});
    }
    for (std::size_t ri = 0; ri < results.size(); ++ri) {
      int x = pad + static_cast<int>(ri) * block_w + gap;
      for (const auto s : options.segmenters) {
        std::size_t ci = 0;
        for (const auto& c : results[ri].combos) {
          if (c.segmenter != s) continue;
          const int bh = static_cast<int>(std::lround(c.accuracy() * h));
          fill_rect(chart, x, pad + h - bh, x + bar_w, pad + h, bar_colours[ci % bar_colours.size()]);
          x += bar_w + 1;
          ++ci;
        }
        x += group_gap;
      }
      fill_rect(chart, pad + static_cast<int>(ri + 1) * block_w, pad,
                pad + static_cast<int>(ri + 1) * block_w + 1, pad + h, {0, 0, 0});
    }
    fill_rect(chart, pad, pad + h, chart.width - pad, pad + h + 1, {0, 0, 0});
    // Enough words that the quick look reads without the script: tick labels, a title,
    // the classifiers' colours.
    for (const int t : {0, 50, 90, 100}) {
      const std::string label = std::to_string(t);
      draw_text(chart, pad - 5 - text_width(label), pad + h - t * h / 100 - 3, label, {0, 0, 0});
    }
    draw_text(chart, pad, 6, "ACCURACY % (TABLE.MD)", {0, 0, 0});
    int lx = pad, ly = pad + h + 6;
    for (std::size_t ci = 0; ci < options.classifiers.size(); ++ci) {
      const std::string_view name = to_string(options.classifiers[ci]);
      if (lx > pad && lx + 10 + text_width(name) > chart.width) {  // the next line of the legend
        lx = pad;
        ly += 12;
      }
      fill_rect(chart, lx, ly, lx + 7, ly + 7, bar_colours[ci % bar_colours.size()]);
      draw_text(chart, lx + 10, ly, name, {0, 0, 0});
      lx += 10 + text_width(name) + 10;
    }
    if (auto w = platform::write_png(path("chart.png"), chart); !w) {
      return std::unexpected(w.error());
    }
  }

  // What report_figures.py draws from (docs/bench.md, "The report"), and the
  // bench's own quick-look pictures under the figures' names, which the script replaces.
  std::ofstream index(path("birdseye.csv"));
  index << "scenario,map_file,truth_file,width_px,height_px,cell_m,forward_min_m,left_max_m\n";
  for (const auto& r : results) {
    if (!r.overlay_image.empty()) {
      if (auto w = platform::write_png(path("camera_" + r.scenario + ".png"), r.overlay_image); !w) {
        return std::unexpected(w.error());
      }
      std::ofstream pts(path("overlay_" + r.scenario + ".csv"));
      pts << "u_px,v_px,label,truth\n";
      ImageRgb8 img = r.overlay_image;
      for (const auto& p : r.overlay_points) {
        char buf[96];
        std::snprintf(buf, sizeof buf, "%.2f,%.2f,%s,%s\n", static_cast<double>(p.u),
                      static_cast<double>(p.v), std::string(to_string(p.label)).c_str(),
                      std::string(to_string(p.truth)).c_str());
        pts << buf;
        const int u = static_cast<int>(std::lround(p.u)), v = static_cast<int>(std::lround(p.v));
        fill_rect(img, u - 1, v - 1, u + 2, v + 2, class_colour(p.label, {255, 255, 255}));
      }
      if (!pts) return fail(Error::io_error, path("overlay_" + r.scenario + ".csv") + ": write failed");
      const std::string title = r.scenario + ": laser points, color + likelihood labels";
      const ImageRgb8 framed = frame_terrain_picture(img, LegendFrame{.title = title,
                                                                      .unknown_colour = {255, 255, 255},
                                                                      .unknown_label = "unknown",
                                                                      .px_per_m = 0.0,
                                                                      .note = "perspective view: no scale"});
      if (auto w = platform::write_png(path("overlay_" + r.scenario + ".png"), framed); !w) {
        return std::unexpected(w.error());
      }
    }
    if (!r.birdseye.empty()) {
      if (auto w = write_birdseye(r, dir, index); !w) return w;
    }
    if (!r.model.materials.empty() &&
        !intensity::tools::write_model_summary(path("curves_" + r.scenario + ".csv"), r.model)) {
      return fail(Error::io_error, path("curves_" + r.scenario + ".csv") + ": write failed");
    }
    if (options.segment_records) {
      if (auto w = write_segments(path("segments_" + r.scenario + ".csv"), r); !w) return w;
      if (auto w = write_segment_points(path("segment_points_" + r.scenario + ".csv"), r); !w) return w;
    }
    std::ofstream can(path("can_" + r.scenario + ".log"));
    for (const auto& l : r.can_trace) can << l << '\n';
    std::ofstream gait(path("gait_" + r.scenario + ".txt"));
    gait << "# t_s gait active_class reason\n";
    for (const auto& l : r.gait_log) gait << l << '\n';
  }

  if (!index) return fail(Error::io_error, path("birdseye.csv") + ": write failed");

  std::ofstream fm(path("faults.md"));
  fm << "# Injected faults\n\n| scenario | fault | at s | counted | detected after s | recovered after s | "
        "verdict | limits |\n"
     << "|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    for (const auto& f : r.faults) {
      char buf[256];
      std::snprintf(buf, sizeof buf, "| %s | %s | %.2f | %s | %.3f | %.3f | %s | %s |\n", r.scenario.c_str(),
                    to_string(f.spec.kind), f.spec.at_s, f.counted ? "yes" : "NO", f.detect_s, f.recover_s,
                    f.passed ? "pass" : "FAIL", f.note.c_str());
      fm << buf;
    }
    char buf[200];
    std::snprintf(
        buf, sizeof buf,
        "\n%s: corrupted scans used %llu, scans dropped %llu, bad checksums %llu, reconnects %llu, camera "
        "stalls %llu, bus-off %llu\n",
        r.scenario.c_str(), static_cast<unsigned long long>(r.corrupted_scans_used),
        static_cast<unsigned long long>(r.scans_dropped), static_cast<unsigned long long>(r.bad_checksums),
        static_cast<unsigned long long>(r.reconnects), static_cast<unsigned long long>(r.camera_stalls),
        static_cast<unsigned long long>(r.bus_offs));
    fm << buf;
  }
  return {};
}

}  // namespace footing::bench::hil
