// libFuzzer target: the intensity model codec (model_codec.cpp). Each input is decoded
// twice: as a whole file, and as the payload of a file whose header (magic, version,
// size, CRC-32) the harness writes, so the fuzzer gets past the checksum into the field
// checks. Whatever decodes must respect the documented limits and re-encode to the very
// same bytes (the format has one encoding per model), which must decode again.
#include <boost/crc.hpp>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "footing/intensity/model_codec.hpp"

using namespace footing::intensity;

namespace {

void check(std::span<const std::uint8_t> file) {
  const auto model = decode_model(file);
  if (!model) {
    if (model.error().message.empty()) std::abort();
    return;
  }
  if (model->materials.empty() || model->materials.size() > kMaxMaterials) std::abort();
  if (model->bin_count == 0 || model->bin_count > kMaxBins) std::abort();
  if (!(model->bin_m > 0.0) || !std::isfinite(model->bin_m) || !std::isfinite(model->range_lo_m))
    std::abort();
  for (const MaterialModel& m : model->materials) {
    if (m.name.empty() || m.bins.size() != model->bin_count) std::abort();
  }
  const std::vector<std::uint8_t> again = encode_model(*model);
  if (again.size() != file.size() || !std::equal(again.begin(), again.end(), file.begin())) std::abort();
  if (!decode_model(again)) std::abort();
}

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  check(in);
  // The same bytes as a payload behind a correct header.
  std::vector<std::uint8_t> file = {'F', 'T', 'I', 'M'};
  put_u32(file, kModelFormatVersion);
  put_u32(file, static_cast<std::uint32_t>(size));
  boost::crc_32_type crc;
  crc.process_bytes(data, size);
  put_u32(file, crc.checksum());
  file.insert(file.end(), in.begin(), in.end());
  check(file);
  return 0;
}
