// The segment classifier of Algorithm 1 backed by footing::intensity::Classifier
// (paper 002's distance-binned intensity model). confidence = SegmentLabel::margin:
// the vote margin (0..1) for majority/probability_vote, nats for likelihood.
#pragma once

#include "footing/intensity/classifier.hpp"
#include "footing/pipeline/segment_classifier.hpp"

namespace footing::pipeline {

class IntensitySegmentClassifier final : public SegmentClassifier {
 public:
  // With the likelihood's contamination fit on, segments up to this many readings keep
  // their densities between its passes (intensity::SegmentScratch, 32 bytes a reading:
  // 1 MB); larger ones recompute them. The default rule needs no scratch.
  static constexpr std::size_t kDefaultScratchPoints = 32768;

  // `classifier` must outlive this adapter. method: a segment method (majority,
  // probability_vote or likelihood; point methods vote, see classifier.hpp). Allocates
  // the scratch (start-up only).
  IntensitySegmentClassifier(const intensity::Classifier& classifier, intensity::Method method,
                             std::size_t scratch_points = kDefaultScratchPoints)
      : classifier_(classifier),
        method_(method),
        scratch_(method == intensity::Method::likelihood && intensity::fits_contamination(classifier.options())
                     ? scratch_points
                     : 0) {}

  [[nodiscard]] SegmentVerdict classify(std::span<const float> range_m,
                                        std::span<const float> intensity) noexcept override {
    const intensity::SegmentLabel l = classifier_.classify_segment(range_m, intensity, method_, &scratch_);
    return {l.terrain, l.terrain == TerrainClass::unknown ? 0.0F : l.margin};
  }

 private:
  const intensity::Classifier& classifier_;
  intensity::Method method_;
  intensity::SegmentScratch scratch_;
};

}  // namespace footing::pipeline
