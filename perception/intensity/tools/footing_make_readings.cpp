// footing-make-readings: writes synthetic labelled readings (synthetic.hpp) as a readings
// CSV, for trying the tools and measuring them end to end.
#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>

#include "footing/tool/run_tool.hpp"
#include "synthetic.hpp"

using namespace footing::intensity::tools;

namespace {

struct Options {
  std::string out;
  std::size_t per = 100000;
  std::size_t seg = 1;
  std::uint64_t seed = 1;
};

void define_options(CLI::App& app, Options& o) {
  app.add_option("--out", o.out, "output file")->type_name("FILE.csv")->required();
  app.add_option("--per-material", o.per, "readings per material")
      ->type_name("N")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--segment-size", o.seg, "rows per segment; a segment's ranges lie within 5 cm")
      ->type_name("K")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--seed", o.seed, "random seed")->type_name("S")->capture_default_str();
}

int make_readings(const Options& o) {
  const std::string& out = o.out;
  const std::size_t per = o.per, seg = o.seg;
  const std::uint64_t seed = o.seed;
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

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "footing-make-readings",
      "Writes synthetic readings of grass, sand, concrete and metal with known per-range distributions "
      "(columns range_m,intensity,material,segment).",
      [&](CLI::App& app) { define_options(app, o); }, [&] { return make_readings(o); });
}
