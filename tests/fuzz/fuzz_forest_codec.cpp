// libFuzzer target: the object forest codec (perception/objects/src/random_forest_codec.cpp).
// Each input is decoded twice: as a whole file, and as the payload of a file whose header
// (magic, version, size, CRC-32) the harness writes, so the fuzzer gets past the checksum
// into the field and tree checks. Whatever decodes must respect the documented limits,
// build an evaluator whose predictions are probabilities over the model's classes, and
// re-encode to the very same bytes (the format has one encoding per model).
#include <boost/crc.hpp>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "footing/objects/random_forest.hpp"

using namespace footing;
using namespace footing::objects;

namespace {

void check(std::span<const std::uint8_t> file) {
  const auto model = decode_forest_model(file);
  if (!model) {
    if (model.error().message.empty()) std::abort();
    return;
  }
  if (model->trees.empty() || model->trees.size() > kMaxForestTrees) std::abort();
  if (model->feature_names.empty() || model->feature_names.size() > kMaxForestFeatures) std::abort();
  if (model->classes.size() < 2 || model->classes.size() > kObjectClassCount) std::abort();
  const std::vector<std::uint8_t> again = encode_forest_model(*model);
  if (again.size() != file.size() || !std::equal(again.begin(), again.end(), file.begin())) std::abort();
  const auto forest = RandomForest::create(*model);
  if (!forest || forest->max_depth() > kMaxTreeDepth) std::abort();
  // Two feature vectors: all zeros, and the first threshold's value in every slot.
  std::vector<float> x(forest->feature_count(), 0.0F);
  for (int pass = 0; pass < 2; ++pass) {
    const auto p = forest->predict(x);
    if (!p) std::abort();
    double sum = 0.0;
    for (const double v : p->probability) {
      if (!(v >= 0.0 && v <= 1.0 + 1e-6)) std::abort();
      sum += v;
    }
    if (std::abs(sum - 1.0) > 1e-3) std::abort();
    if (std::find(model->classes.begin(), model->classes.end(), p->label) == model->classes.end())
      std::abort();
    std::fill(x.begin(), x.end(), model->trees[0].nodes[0].threshold);
  }
}

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  check(in);
  std::vector<std::uint8_t> file = {'F', 'T', 'R', 'F'};
  put_u32(file, kForestFormatVersion);
  put_u32(file, static_cast<std::uint32_t>(size));
  boost::crc_32_type crc;
  crc.process_bytes(data, size);
  put_u32(file, crc.checksum());
  file.insert(file.end(), in.begin(), in.end());
  check(file);
  return 0;
}
