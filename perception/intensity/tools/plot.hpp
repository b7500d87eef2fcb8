// The paper's Fig. 2: mean intensity against range per material with a band of one
// standard deviation, drawn into an ImageRgb8 (written as PNG by the tool).
#pragma once

#include "footing/core/image.hpp"
#include "footing/intensity/model.hpp"

namespace footing::intensity::tools {

// Only valid bins are drawn; the curve breaks where a material is unknown. Allocates.
ImageRgb8 plot_curves(const IntensityModel& model, int width = 960, int height = 600);

}  // namespace footing::intensity::tools
