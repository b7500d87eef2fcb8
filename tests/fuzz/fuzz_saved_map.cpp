// libFuzzer target: the saved map codec (perception/localisation/src/saved_map_codec.cpp),
// issue 19's map of an earlier run. Each input is decoded twice: as a whole file, and as
// the payload behind a correct header (framed_file.hpp's frame_file), so the fuzzer gets
// past the checksum into the grid and cell checks. Whatever decodes must pass
// check_saved_map, respect the documented limits, and re-encode to the very same bytes
// (one encoding per map).
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>
#include <vector>

#include "footing/core/framed_file.hpp"
#include "footing/localisation/saved_map.hpp"

using namespace footing;
using namespace footing::localisation;

namespace {

void check(std::span<const std::uint8_t> file) {
  const auto map = decode_saved_map(file);
  if (!map) {
    if (map.error().message.empty()) std::abort();
    return;
  }
  if (!check_saved_map(*map)) std::abort();
  if (map->width == 0 || map->height == 0 || map->cells() > kMaxSavedMapCells) std::abort();
  if (map->note.size() > kMaxSavedMapNoteBytes) std::abort();
  const std::vector<std::uint8_t> again = encode_saved_map(*map);
  if (again.size() != file.size() || !std::equal(again.begin(), again.end(), file.begin())) std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::span<const std::uint8_t> in(data, size);
  check(in);
  check(frame_file(FileFrame{{'F', 'T', 'L', 'M'}, kSavedMapFormatVersion, "a saved map"}, in));
  return 0;
}
