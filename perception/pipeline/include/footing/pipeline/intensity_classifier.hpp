// The segment classifier of Algorithm 1 backed by footing::intensity::Classifier
// (paper 002's distance-binned intensity model). confidence = SegmentLabel::margin:
// the vote margin (0..1) for majority/probability_vote, nats for likelihood.
#pragma once

#include "footing/intensity/classifier.hpp"
#include "footing/pipeline/segment_classifier.hpp"

namespace footing::pipeline {

class IntensitySegmentClassifier final : public SegmentClassifier {
 public:
  // `classifier` must outlive this adapter. method: a segment method (majority,
  // probability_vote or likelihood; point methods vote, see classifier.hpp).
  IntensitySegmentClassifier(const intensity::Classifier& classifier, intensity::Method method) noexcept
      : classifier_(classifier), method_(method) {}

  [[nodiscard]] SegmentVerdict classify(std::span<const float> range_m,
                                        std::span<const float> intensity) noexcept override {
    const intensity::SegmentLabel l = classifier_.classify_segment(range_m, intensity, method_);
    return {l.terrain, l.terrain == TerrainClass::unknown ? 0.0F : l.margin};
  }

 private:
  const intensity::Classifier& classifier_;
  intensity::Method method_;
};

}  // namespace footing::pipeline
