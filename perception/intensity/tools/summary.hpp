// The training summary CSV (docs/file-formats.md, "Intensity training summary CSV"): one
// row per material and fitted bin. footing-train --summary writes it, and so does the
// bench's report (curves_<scenario>.csv), for the Fig. 2 figure drawn by
// bench/hil/tools/report_figures.py.
#pragma once

#include <string>

#include "footing/intensity/model.hpp"

namespace footing::intensity::tools {

// false when the file cannot be opened or written.
bool write_model_summary(const std::string& path, const IntensityModel& model);

}  // namespace footing::intensity::tools
