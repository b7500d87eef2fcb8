// Runs two builds of the segmenter (variant.cpp) alternately, in random order per round,
// on one binary PPM (P6) and prints each one's median and minimum thread CPU time and
// the median over rounds of time(new) / time(old) measured back to back: on a shared,
// noisy machine that paired ratio is far steadier than two separate runs.
//   ab IMAGE.ppm [ROUNDS=30] [SIGMA=0.8]
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <random>
#include <string>
#include <vector>

extern "C" double old_segment(const std::uint8_t*, int, int, float, std::uint64_t*);
extern "C" double new_segment(const std::uint8_t*, int, int, float, std::uint64_t*);

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fprintf(stderr, "usage: ab IMAGE.ppm [ROUNDS] [SIGMA]\n");
    return 2;
  }
  std::ifstream f(argv[1], std::ios::binary);
  std::string magic;
  int w = 0, h = 0, maxval = 0;
  f >> magic >> w >> h >> maxval;
  f.get();
  if (magic != "P6" || maxval != 255 || w <= 0 || h <= 0) {
    std::fprintf(stderr, "ab: %s is not an 8-bit P6 PPM\n", argv[1]);
    return 2;
  }
  std::vector<std::uint8_t> rgb(3 * static_cast<std::size_t>(w) * static_cast<std::size_t>(h));
  f.read(reinterpret_cast<char*>(rgb.data()), static_cast<std::streamsize>(rgb.size()));
  const int rounds = argc > 2 ? std::stoi(argv[2]) : 30;
  const float sigma = argc > 3 ? std::stof(argv[3]) : 0.8F;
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
  return 0;
}
