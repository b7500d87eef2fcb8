// The Intensity segmenter's range normalisation from the trained intensity model: per range
// bin, the mean over materials of ln(mean intensity), i.e. the log of the materials'
// geometric-mean curve (paper 002's Fig. 2 averaged over materials). Dividing a reading by
// it removes the sensor's range fall-off (and, on the robot's fixed geometry, the incidence
// that comes with the range) and keeps the ratios between materials, which is what the
// segmenter's delta is a threshold on (docs/segmentation.md, "The Intensity segmenter").
#pragma once

#include "footing/intensity/model.hpp"
#include "footing/segmentation/point_segmenters.hpp"

namespace footing::pipeline {

// Uses the bins where every material with a fitted bin is fitted (so the curve does not
// jump where one material's trained range ends); other bins take the nearest such bin's
// value. With no such bin, each bin averages the materials fitted there and unfitted bins
// take the nearest fitted one; a model with no fitted bin gives an empty reference (no
// normalisation). Allocates (start-up only).
[[nodiscard]] segmentation::IntensityReference intensity_reference(const intensity::IntensityModel& model);

}  // namespace footing::pipeline
