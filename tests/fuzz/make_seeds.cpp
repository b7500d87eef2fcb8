// Writes the binary seed files of tests/fuzz/seeds (the text seeds are copies of the
// repository's own examples). Run by hand when a format changes, from the repository root:
//   clang++-16 -std=c++2b -U__cpp_concepts -D__cpp_concepts=202002L -Iperception/core/include \
//     -Iperception/intensity/include -Iplatform/include tests/fuzz/make_seeds.cpp \
//     perception/intensity/src/model_codec.cpp perception/intensity/src/distribution.cpp \
//     platform/src/record.cpp platform/src/image_io.cpp -lpng -lturbojpeg -o /tmp/make_seeds
//   /tmp/make_seeds tests/fuzz/seeds
// Every seed is small (libFuzzer mutates small inputs fastest) and valid, so that the
// fuzzers start from inputs that reach the end of each parser.
#include <turbojpeg.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "footing/intensity/model_codec.hpp"
#include "footing/platform/image_io.hpp"
#include "footing/platform/record.hpp"

namespace fs = std::filesystem;
using namespace footing;

namespace {

void write_file(const fs::path& p, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(p.parent_path());
  std::ofstream out(p, std::ios::binary);
  out.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  if (!out) {
    std::fprintf(stderr, "make_seeds: cannot write %s\n", p.c_str());
    std::exit(1);
  }
}

std::vector<std::uint8_t> read_file(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

ImageRgb8 test_image(int w, int h) {
  ImageRgb8 img;
  img.resize(w, h);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      std::uint8_t* p = img.pixel(x, y);
      p[0] = static_cast<std::uint8_t>(x * 255 / w);
      p[1] = static_cast<std::uint8_t>(y * 255 / h);
      p[2] = static_cast<std::uint8_t>((x + y) % 2 ? 200 : 40);
    }
  }
  return img;
}

std::vector<std::uint8_t> jpeg_of(const ImageRgb8& img, int subsamp) {
  tjhandle h = tjInitCompress();
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  if (tjCompress2(h, img.data.data(), img.width, static_cast<int>(img.stride_bytes), img.height, TJPF_RGB,
                  &buf, &size, subsamp, 50, 0) != 0) {
    std::fprintf(stderr, "make_seeds: %s\n", tjGetErrorStr2(h));
    std::exit(1);
  }
  std::vector<std::uint8_t> out(buf, buf + size);
  tjFree(buf);
  tjDestroy(h);
  return out;
}

intensity::IntensityModel small_model() {
  intensity::IntensityModel m;
  m.range_lo_m = 0.5;
  m.bin_m = 0.5;
  m.bin_count = 3;
  m.min_per_bin = 50;
  m.max_borrow_bins = 1;
  const char* names[] = {"grass", "concrete"};
  for (int k = 0; k < 2; ++k) {
    intensity::MaterialModel mat;
    mat.name = names[k];
    mat.terrain = k == 0 ? TerrainClass::grass : TerrainClass::concrete;
    for (std::uint32_t b = 0; b < m.bin_count; ++b) {
      intensity::BinModel bin;
      bin.valid = b != 2 || k == 0;  // one unknown bin
      bin.n_own = bin.valid ? 120 + b : 3;
      bin.n_fit = bin.valid ? 150 + b : 0;
      bin.borrow_bins = b == 1 ? 1 : 0;
      bin.mean = 1000.0 + 300.0 * k - 50.0 * b;
      bin.stddev = 80.0;
      bin.dist.family = static_cast<intensity::Family>((b + k) % 3);
      bin.dist.p1 = bin.dist.family == intensity::Family::lognormal ? 6.9 : bin.mean;
      bin.dist.p2 = bin.dist.family == intensity::Family::lognormal ? 0.08 : 80.0;
      bin.ks = 0.05;
      mat.bins.push_back(bin);
    }
    m.materials.push_back(mat);
  }
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_seeds SEEDS_DIR\n");
    return 2;
  }
  const fs::path seeds = argv[1];

  // image_io: a PNG, a PPM and a 16-bit PGM of a 6x4 picture, plus an 8-bit PGM.
  const ImageRgb8 img = test_image(6, 4);
  const fs::path tmp = fs::temp_directory_path() / "footing-make-seeds";
  fs::create_directories(tmp);
  if (!platform::write_png((tmp / "a.png").string(), img) ||
      !platform::write_ppm((tmp / "a.ppm").string(), img))
    return 1;
  platform::ImageU16 labels{5, 3, {0, 1, 1, 2, 2, 0, 1, 65535, 2, 2, 3, 3, 3, 4, 4}};
  if (!platform::write_pgm16((tmp / "a.pgm").string(), labels)) return 1;
  write_file(seeds / "image_io" / "rgb_6x4.png", read_file(tmp / "a.png"));
  write_file(seeds / "image_io" / "rgb_6x4.ppm", read_file(tmp / "a.ppm"));
  write_file(seeds / "image_io" / "labels_5x3_16bit.pgm", read_file(tmp / "a.pgm"));
  const std::string pgm8 = "P5\n# 8-bit\n4 2\n255\nabcdefgh";
  write_file(seeds / "image_io" / "grey_4x2_8bit.pgm", {pgm8.begin(), pgm8.end()});
  fs::remove_all(tmp);

  // pixel_convert: [format, width - 1, height - 1, stride adjustment + 8] + frame bytes
  // (tests/fuzz/fuzz_pixel_convert.cpp).
  {
    std::vector<std::uint8_t> yuyv = {0, 7, 3, 8};  // 8x4, packed
    for (int i = 0; i < 8 * 4 * 2; ++i)
      yuyv.push_back(static_cast<std::uint8_t>(i % 2 ? 128 + i : 16 + 3 * i));
    write_file(seeds / "pixel_convert" / "yuyv_8x4", yuyv);
    std::vector<std::uint8_t> padded = {0, 5, 2, 12};  // 6x3, 4 bytes of row padding
    for (int i = 0; i < (12 + 4) * 3; ++i) padded.push_back(static_cast<std::uint8_t>(i * 7));
    write_file(seeds / "pixel_convert" / "yuyv_6x3_padded", padded);
    std::vector<std::uint8_t> rgb = {2, 3, 1, 8};  // 4x2 RGB24
    for (int i = 0; i < 4 * 2 * 3; ++i) rgb.push_back(static_cast<std::uint8_t>(i * 11));
    write_file(seeds / "pixel_convert" / "rgb24_4x2", rgb);
    for (const auto& [name, subsamp] :
         {std::pair{"mjpeg_16x8_420", TJSAMP_420}, std::pair{"mjpeg_16x8_422", TJSAMP_422}}) {
      std::vector<std::uint8_t> mj = {1, 15, 7, 8};
      const auto j = jpeg_of(test_image(16, 8), subsamp);
      mj.insert(mj.end(), j.begin(), j.end());
      write_file(seeds / "pixel_convert" / name, mj);
    }
  }

  // model_codec: a 2-material, 3-bin model.
  write_file(seeds / "model_codec" / "two_materials_3_bins.ftim", intensity::encode_model(small_model()));

  // record_reader: one segment with one record of each stream kind.
  {
    const fs::path dir = fs::temp_directory_path() / "footing-make-seeds-rec";
    fs::remove_all(dir);
    auto w = platform::RecordWriter::open({dir, 1U << 20, 64U << 10});
    if (!w) return 1;
    auto put = [&](platform::StreamId s, Nanoseconds t, std::string_view text) {
      if (!(*w)->write(s, t, std::as_bytes(std::span(text.data(), text.size())))) std::exit(1);
    };
    put(platform::StreamId::annotation, 1'000, "fuzz seed");
    put(platform::StreamId::scip_bytes, 2'000, "MD0000108001000\n00P\n");
    put(platform::StreamId::can_rx, 3'000, "(0.000003) can0 120#0011223344556677");
    put(platform::StreamId::gpio_event, 4'000,
        std::string_view("\x01\x01\0\0\0\0\0\0\xa0\x0f\0\0\0\0\0\0", 16));
    w->reset();
    write_file(seeds / "record_reader" / "four_records.frec", read_file(dir / "footing-000000000001.frec"));
    fs::remove_all(dir);
  }
  return 0;
}
