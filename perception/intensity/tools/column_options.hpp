// The readings file's column names on the command line, the same in footing-train and
// footing-classify (readings.hpp's ColumnSpec, its defaults shown in --help).
// Header-only and included by the programs alone: the tool-support library they link
// has no command line (it does not use CLI11).
#pragma once

#include "footing/tool/run_tool.hpp"
#include "readings.hpp"

namespace footing::intensity::tools {

inline void add_column_options(CLI::App& app, ColumnSpec& spec) {
  tool::add_defaulted_option(app, "--range-column", spec.range, "name of the range column", "NAME");
  tool::add_defaulted_option(app, "--intensity-column", spec.intensity, "name of the intensity column",
                             "NAME");
  tool::add_defaulted_option(app, "--material-column", spec.material, "name of the material column", "NAME");
}

}  // namespace footing::intensity::tools
