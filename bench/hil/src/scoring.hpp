// How a label is scored against the world's truth, and which intensity method a bench
// classifier is: shared by the streaming score, the sweep evaluation and the rig.
#pragma once

#include <cstddef>

#include "footing/bench/hil/bench_run.hpp"
#include "footing/core/terrain_class.hpp"
#include "footing/intensity/classifier.hpp"

namespace footing::bench::hil {

// Segment classifier of the bench table for a BenchClassifier (simple has none).
inline intensity::Method method_of(BenchClassifier c) noexcept {
  switch (c) {
    case BenchClassifier::simple: return intensity::Method::simple;
    case BenchClassifier::majority: return intensity::Method::majority;
    case BenchClassifier::probability_vote: return intensity::Method::probability_vote;
    case BenchClassifier::likelihood: return intensity::Method::likelihood;
  }
  return intensity::Method::likelihood;
}

// One point: unknown truth is not scored; an unknown label counts as wrong.
inline void score(ComboResult& r, TerrainClass label, TerrainClass truth) noexcept {
  if (truth == TerrainClass::unknown) return;
  ++r.points;
  const auto t = static_cast<std::size_t>(truth);
  const auto l = static_cast<std::size_t>(label);
  ++r.confusion[t][l];
  if (label == truth) {
    ++r.correct;
    ++r.per_class[t].true_positive;
  } else {
    ++r.per_class[t].false_negative;
    if (label == TerrainClass::unknown)
      ++r.unknown;
    else
      ++r.per_class[l].false_positive;
  }
}

}  // namespace footing::bench::hil
