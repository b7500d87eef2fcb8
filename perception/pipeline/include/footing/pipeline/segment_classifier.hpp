// What Algorithm 1 asks of a classifier (line 4, C(p, I)): the laser readings of one
// segment in, a terrain class and a confidence out. The pipeline does not care how;
// intensity_classifier.hpp adapts footing::intensity::Classifier, tests use stubs.
#pragma once

#include <span>

#include "footing/core/terrain_class.hpp"

namespace footing::pipeline {

struct SegmentVerdict {
  TerrainClass terrain = TerrainClass::unknown;
  // The classifier's own margin for its decision (larger = surer; 0 when unknown). Its
  // unit depends on the classifier (intensity_classifier.hpp says which).
  float confidence = 0.0F;
};

class SegmentClassifier {
 public:
  virtual ~SegmentClassifier() = default;
  // range_m and intensity are parallel, one entry per point of the segment (>= 1 point).
  // Called on the real-time path: must not allocate, throw or block.
  [[nodiscard]] virtual SegmentVerdict classify(std::span<const float> range_m,
                                                std::span<const float> intensity) noexcept = 0;
};

}  // namespace footing::pipeline
