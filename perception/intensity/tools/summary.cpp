// See summary.hpp.
#include "summary.hpp"

#include <cstdio>

#include "footing/core/terrain_class.hpp"

namespace footing::intensity::tools {

bool write_model_summary(const std::string& path, const IntensityModel& model) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (f == nullptr) return false;
  // sd and terrain were added after the first nine columns: readers of the old header
  // still find theirs in place.
  std::fprintf(f, "material,bin_lo_m,bin_hi_m,n,mean,family,p1,p2,ks,sd,terrain\n");
  for (const MaterialModel& m : model.materials) {
    for (std::uint32_t b = 0; b < model.bin_count; ++b) {
      const BinModel& bin = m.bins[b];
      if (!bin.valid) continue;
      std::fprintf(f, "%s,%.4f,%.4f,%u,%.6g,%s,%.9g,%.9g,%.6f,%.6g,%s\n", m.name.c_str(), model.bin_lo_m(b),
                   model.bin_lo_m(b + 1), bin.n_fit, bin.mean,
                   std::string(to_string(bin.dist.family)).c_str(), bin.dist.p1, bin.dist.p2, bin.ks,
                   bin.stddev, std::string(to_string(m.terrain)).c_str());
    }
  }
  const bool ok = std::ferror(f) == 0;
  return std::fclose(f) == 0 && ok;
}

}  // namespace footing::intensity::tools
