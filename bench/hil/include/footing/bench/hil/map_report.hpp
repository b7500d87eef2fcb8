// The terrain map's part of the report (docs/bench.md, "The terrain map's scores"):
// map_metrics.csv (one row per scenario), the section of table.md, and per scenario the
// bird's-eye mosaic's data (maplayers_<s>.csv) that report_figures.py draws per layer.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "footing/bench/hil/bench_run.hpp"
#include "footing/core/detailed_error.hpp"

namespace footing::bench::hil {

// The header line of map_metrics.csv (no newline) and one scenario's row.
std::string map_metrics_header();
std::string map_metrics_row(const ScenarioResult& r);
// The "Terrain map" section of table.md.
void write_map_section(std::ostream& md, const std::vector<ScenarioResult>& results);
// map_metrics.csv and every scenario's maplayers_<s>.csv in dir.
Detailed<void> write_map_report(const std::string& dir, const std::vector<ScenarioResult>& results);

}  // namespace footing::bench::hil
