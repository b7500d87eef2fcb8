// footing-make-readings: writes synthetic labelled readings (synthetic.hpp) as a readings
// CSV, for trying the tools and measuring them end to end.
#include <cstdio>
#include <memory>
#include <string>

#include "args.hpp"
#include "synthetic.hpp"

using namespace footing::intensity::tools;

namespace {
constexpr const char* kUsage = R"(usage: footing-make-readings --out FILE.csv [--per-material N] [--segment-size K] [--seed S]

Writes synthetic readings of grass, sand, concrete and metal with known per-range
distributions (columns range_m,intensity,material,segment).

  --out FILE.csv       output file
  --per-material N     readings per material (default 100000)
  --segment-size K     rows per segment; a segment's ranges lie within 5 cm (default 1)
  --seed S             random seed (default 1)
  --help               this text
)";
}  // namespace

int main(int argc, char** argv) {
  const Args args = parse_args(argc, argv, {"out", "per-material", "segment-size", "seed"});
  if (args.help) {
    std::fputs(kUsage, stdout);
    return 0;
  }
  std::size_t per = 100000, seg = 1;
  std::uint64_t seed = 1;
  std::string error = args.error;
  if (error.empty() && !args.get("out")) error = "--out is required";
  if (const auto v = args.get("per-material"); error.empty() && v && (!parse_number(*v, per) || per == 0)) error = "--per-material must be a positive integer";
  if (const auto v = args.get("segment-size"); error.empty() && v && (!parse_number(*v, seg) || seg == 0)) error = "--segment-size must be a positive integer";
  if (const auto v = args.get("seed"); error.empty() && v && !parse_number(*v, seed)) error = "--seed must be an integer";
  if (!error.empty()) {
    std::fprintf(stderr, "footing-make-readings: %s\n%s", error.c_str(), kUsage);
    return 2;
  }
  const std::string out = *args.get("out");
  const SyntheticReadings r = make_synthetic(per, seg, seed);
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(out.c_str(), "wb"), &std::fclose);
  if (!f) {
    std::fprintf(stderr, "footing-make-readings: %s: cannot open for writing\n", out.c_str());
    return 1;
  }
  std::fputs("range_m,intensity,material,segment\n", f.get());
  for (std::size_t i = 0; i < r.range_m.size(); ++i) {
    std::fprintf(f.get(), "%.4f,%.1f,%s,s%u\n", static_cast<double>(r.range_m[i]), static_cast<double>(r.intensity[i]),
                 kSyntheticMaterials[r.material[i]].c_str(), r.segment[i]);
  }
  if (std::fclose(f.release()) != 0) {
    std::fprintf(stderr, "footing-make-readings: %s: write error\n", out.c_str());
    return 1;
  }
  std::printf("wrote %zu readings to %s\n", r.range_m.size(), out.c_str());
  return 0;
}
