// Runs two builds of the segmenter (variant.cpp) alternately, in random order per round,
// on one binary PPM (P6) and prints each one's median and minimum thread CPU time and
// the median over rounds of time(new) / time(old) measured back to back: on a shared,
// noisy machine that paired ratio is far steadier than two separate runs.
//   ab IMAGE.ppm [ROUNDS=30] [SIGMA=0.8]
// Built by ab.sh, not by CMake (it links two revisions of the segmenter into one
// program); its command line is the other tools' (footing::tool::run_tool, header-only).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "footing/tool/run_tool.hpp"

extern "C" double old_segment(const std::uint8_t*, int, int, float, std::uint64_t*);
extern "C" double new_segment(const std::uint8_t*, int, int, float, std::uint64_t*);

namespace {

struct Options {
  std::string image;
  int rounds = 30;
  float sigma = 0.8F;
};

int run(const Options& o) {
  std::ifstream f(o.image, std::ios::binary);
  if (!f) {
    std::fprintf(stderr, "ab: %s: cannot open for reading\n", o.image.c_str());
    return footing::tool::kExitFailure;
  }
  std::string magic;
  int w = 0, h = 0, maxval = 0;
  f >> magic >> w >> h >> maxval;
  f.get();
  if (magic != "P6" || maxval != 255 || w <= 0 || h <= 0) {
    std::fprintf(stderr, "ab: %s is not an 8-bit P6 PPM\n", o.image.c_str());
    return footing::tool::kExitFailure;
  }
  std::vector<std::uint8_t> rgb(3 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  f.read(reinterpret_cast<char*>(rgb.data()), static_cast<std::streamsize>(rgb.size()));
  if (f.gcount() != static_cast<std::streamsize>(rgb.size())) {
    std::fprintf(stderr, "ab: %s: %lld bytes of pixels, the header says %zu\n", o.image.c_str(),
                 static_cast<long long>(f.gcount()), rgb.size());
    return footing::tool::kExitFailure;
  }
  const int rounds = o.rounds;
  const float sigma = o.sigma;
  using Fn = double (*)(const std::uint8_t*, int, int, float, std::uint64_t*);
  const Fn fn[2] = {old_segment, new_segment};
  std::uint64_t hash[2] = {0, 0};
  std::vector<double> t[2], ratio;
  for (int v = 0; v < 2; ++v) fn[v](rgb.data(), w, h, sigma, &hash[v]);  // warm-up, buffers
  std::mt19937 rng(1);
  for (int r = 0; r < rounds; ++r) {
    double tr[2];
    const int first = static_cast<int>(rng() & 1U);
    for (int v : {first, 1 - first}) tr[v] = fn[v](rgb.data(), w, h, sigma, &hash[v]);
    t[0].push_back(tr[0]);
    t[1].push_back(tr[1]);
    ratio.push_back(tr[1] / tr[0]);
  }
  auto median = [](std::vector<double> x) {
    std::sort(x.begin(), x.end());
    return x[x.size() / 2];
  };
  const char* name[2] = {"old", "new"};
  for (int v = 0; v < 2; ++v) {
    std::printf("%s cpu_ms_median=%.2f cpu_ms_min=%.2f labels_hash=%016llx\n", name[v], median(t[v]),
                *std::min_element(t[v].begin(), t[v].end()), static_cast<unsigned long long>(hash[v]));
  }
  std::printf("paired_ratio_new_over_old median=%.3f rounds=%d labels %s\n", median(ratio), rounds,
              hash[0] == hash[1] ? "identical" : "DIFFER");
  return footing::tool::kExitOk;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  return footing::tool::run_tool(
      argc, argv, "ab",
      "Times the two segmenter builds linked into this program (old, new: bench/segmentation/ab/ab.sh "
      "builds it from two revisions) alternately on one image, and prints each one's median and minimum "
      "thread CPU time, their labels' hash and the median paired ratio new/old (docs/segmentation.md).",
      [&](CLI::App& app) {
        footing::tool::set_usage(app, "usage: ab IMAGE.ppm [ROUNDS] [SIGMA]");
        app.add_option("image", o.image, "8-bit binary PPM (P6)")->type_name("IMAGE.ppm")->required();
        footing::tool::add_defaulted_option(app, "rounds", o.rounds, "rounds of one run of each build",
                                            "ROUNDS")
            ->check(CLI::Range(1, 100000));
        footing::tool::add_defaulted_option(app, "sigma", o.sigma, "Gaussian smoothing before segmenting",
                                            "SIGMA")
            ->check(CLI::NonNegativeNumber);
      },
      [&] { return run(o); });
}
