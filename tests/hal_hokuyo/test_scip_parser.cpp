// The SCIP parser against the real captures (fed whole, split at every position, byte by
// byte) and against hand-made faults.
#include <catch2/catch.hpp>

#include <string>
#include <vector>

#include "capture.hpp"
#include "footing/hal/hokuyo/scip_codec.hpp"
#include "footing/hal/hokuyo/scip_parser.hpp"
#include "footing/hal/hokuyo/sensor_info.hpp"

using namespace footing::hal::hokuyo;

namespace {

struct Decoded {
  std::vector<std::string> replies;  // "echo/status"
  std::vector<std::vector<std::string>> reply_lines;
  int scans = 0;
  int faults = 0;
  std::string scan_echo;
  std::uint32_t stamp_ms = 0;
  std::vector<std::uint32_t> range_mm, intensity;
};

void take(ScipParser& p, ScipEvent ev, Decoded& d) {
  if (ev == ScipEvent::reply) {
    const auto r = p.reply();
    d.replies.push_back(std::string(r.echo) + "/" + std::string(r.status));
    std::vector<std::string> lines;
    for (auto l : r.lines) lines.emplace_back(l);
    d.reply_lines.push_back(lines);
  } else if (ev == ScipEvent::scan) {
    const auto s = p.scan();
    ++d.scans;
    d.scan_echo = s.echo;
    d.stamp_ms = s.stamp_ms;
    d.range_mm.assign(s.range_mm.begin(), s.range_mm.end());
    d.intensity.assign(s.intensity.begin(), s.intensity.end());
  } else if (ev == ScipEvent::fault) {
    ++d.faults;
  }
}

// Feeds `bytes` as chunks cut at the given positions.
Decoded parse_split(const std::vector<std::uint8_t>& bytes, std::vector<std::size_t> cuts) {
  ScipParser p(1081);
  Decoded d;
  cuts.push_back(bytes.size());
  std::size_t at = 0;
  for (std::size_t cut : cuts) {
    std::span<const std::uint8_t> chunk(bytes.data() + at, cut - at);
    while (!chunk.empty()) {
      ScipEvent ev{};
      const std::size_t n = p.feed(chunk, ev);
      chunk = chunk.subspan(n);
      take(p, ev, d);
    }
    at = cut;
  }
  return d;
}

Decoded parse_all(const std::vector<std::uint8_t>& bytes) { return parse_split(bytes, {}); }

Decoded parse_bytewise(const std::vector<std::uint8_t>& bytes) {
  std::vector<std::size_t> cuts;
  for (std::size_t i = 1; i < bytes.size(); ++i) cuts.push_back(i);
  return parse_split(bytes, cuts);
}

bool same(const Decoded& a, const Decoded& b) {
  return a.replies == b.replies && a.reply_lines == b.reply_lines && a.scans == b.scans &&
         a.faults == b.faults && a.stamp_ms == b.stamp_ms && a.range_mm == b.range_mm &&
         a.intensity == b.intensity;
}

std::uint64_t sum(const std::vector<std::uint32_t>& v) {
  std::uint64_t s = 0;
  for (auto x : v) s += x;
  return s;
}

std::vector<std::uint8_t> bytes_of(const std::string& s) { return {s.begin(), s.end()}; }

// Two-chunk splits at every position cost O(n^2) bytes of parsing: fine in optimised builds
// (about 1 s), too slow unoptimised under the sanitizers, where every 7th position is split
// (7 is coprime with the 3-character values and the 65-character lines, so the splits
// still fall at every offset within both). Byte-by-byte feeding covers every position in
// every build.
#if defined(NDEBUG) && !defined(__SANITIZE_ADDRESS__)
constexpr std::size_t kSplitStride = 1;
#else
constexpr std::size_t kSplitStride = 7;
#endif

bool all_splits_same(const std::vector<std::uint8_t>& bytes, const Decoded& d) {
  bool all = true;
  for (std::size_t k = 1; k < bytes.size(); k += kSplitStride) all = all && same(parse_split(bytes, {k}), d);
  return all;
}

}  // namespace

TEST_CASE("scip codec: checksum and value decoding") {
  CHECK(scip_checksum("00") == 'P');
  CHECK(scip_checksum("99") == 'b');
  CHECK(scip_checksum("DMIN:23") == '7');
  CHECK(scip_decode("BI9Y") == 4821609U);
  CHECK(scip_decode("0LA") == 1809U);   // first intensity of the UTM-30LX capture
  CHECK(scip_decode("00]") == 45U);
  CHECK(scip_decode("0p") == std::nullopt);  // 'p' (0x70) is outside the encoding
  CHECK(scip_decode("") == std::nullopt);
  CHECK(parse_decimal("0044") == 44U);
  CHECK(parse_decimal("00a4") == std::nullopt);
}

TEST_CASE("scip status codes have names and classes") {
  CHECK(classify_status("ME", "0E") == ScipStatusClass::undefined_command);
  CHECK(classify_status("ME", "10") == ScipStatusClass::denied);
  CHECK(classify_status("ME", "0L") == ScipStatusClass::abnormal);
  CHECK(classify_status("ME", "50") == ScipStatusClass::abnormal);
  CHECK(classify_status("ME", "97") == ScipStatusClass::abnormal);
  CHECK(classify_status("ME", "98") == ScipStatusClass::resumed);
  CHECK(classify_status("BM", "02") == ScipStatusClass::already);
  CHECK(classify_status("CR", "04") == ScipStatusClass::parameter_error);
  CHECK(status_name("0E") == "undefined_command");
  CHECK(status_name("10") == "denied_in_this_state");
  CHECK(status_name("0L") == "abnormal_state");
  CHECK(status_name("73") == "hardware_trouble");
}

TEST_CASE("scan command echoes parse") {
  ScipScanCommand c{};
  REQUIRE(parse_scan_command("ME0000108001100", c));
  CHECK(c.with_intensity);
  CHECK(c.value_count() == 1081);
  REQUIRE(parse_scan_command("GD0044072501", c));
  CHECK(c.start_step == 44);
  CHECK(c.value_count() == 682);
  REQUIRE(parse_scan_command("MD0100020003000;tag", c));
  CHECK(c.cluster == 3);
  CHECK(c.value_count() == 34);
  CHECK_FALSE(parse_scan_command("MD0200010001000", c));  // end before start
  CHECK_FALSE(parse_scan_command("VV", c));
}

TEST_CASE("UTM-30LX capture decodes exactly, however it is split") {
  const auto bytes = footing::test::capture_stream("example_utm_30lx.logr");
  REQUIRE(bytes.size() == 7814);
  const Decoded d = parse_all(bytes);
  CHECK(d.faults == 0);
  REQUIRE(d.replies.size() == 10);
  CHECK(d.replies[0] == "VV/00");
  CHECK(d.replies[4] == "BM/02");      // laser already on
  CHECK(d.replies[5] == "CR00/04");    // not supported
  CHECK(d.replies[9] == "ME0000108001101/00");
  SensorInfo info;
  REQUIRE(apply_info_lines({}, info));
  for (const auto& lines : d.reply_lines) {
    std::vector<std::string_view> v(lines.begin(), lines.end());
    REQUIRE(apply_info_lines(v, info));
  }
  CHECK(info.vendor == "Hokuyo Automatic Co.,Ltd.");
  CHECK(info.product == "SOKUIKI Sensor TOP-URG UTM-30LX");
  CHECK(info.firmware == "P.1.05(17/Apr./2009)");
  CHECK(info.protocol == "SCIP 2.0");
  CHECK(info.serial == "00903971");
  CHECK(info.dmin_mm == 23);
  CHECK(info.dmax_mm == 60000);
  CHECK(info.ares == 1440);
  CHECK(info.amin == 0);
  CHECK(info.amax == 1080);
  CHECK(info.afrt == 540);
  CHECK(info.scan_rpm == 2400);
  CHECK(info.scan_period_ns() == 25'000'000);
  CHECK(info.state == "Sensor works well.");
  CHECK(info.angle_rad(540) == 0.0);
  CHECK(info.angle_rad(541) == Approx(0.25 * 3.14159265358979 / 180.0));

  REQUIRE(d.scans == 1);
  CHECK(d.scan_echo == "ME0000108001100");
  CHECK(d.stamp_ms == 4821609);
  REQUIRE(d.range_mm.size() == 1081);
  REQUIRE(d.intensity.size() == 1081);
  CHECK(*std::min_element(d.range_mm.begin(), d.range_mm.end()) == 45);
  CHECK(*std::max_element(d.range_mm.begin(), d.range_mm.end()) == 5856);
  CHECK(*std::min_element(d.intensity.begin(), d.intensity.end()) == 137);
  CHECK(*std::max_element(d.intensity.begin(), d.intensity.end()) == 16219);
  // Sums and end values from an independent decode of the capture.
  CHECK(sum(d.range_mm) == 1287760);
  CHECK(sum(d.intensity) == 2602800);
  CHECK(d.range_mm[0] == 45);
  CHECK(d.range_mm[1] == 48);
  CHECK(d.intensity[0] == 1809);
  CHECK(d.range_mm[1080] == 49);

  SECTION("byte by byte") { CHECK(same(parse_bytewise(bytes), d)); }
  SECTION("split at every position") { CHECK(all_splits_same(bytes, d)); }
}

TEST_CASE("UXM-30LX-E capture: TM replies and a distance-only scan") {
  const auto bytes = footing::test::capture_stream("example_uxm_30lx_e.logr");
  const Decoded d = parse_all(bytes);
  CHECK(d.faults == 0);
  REQUIRE(d.replies.size() == 21);
  std::vector<std::uint32_t> tm;
  for (std::size_t i = 0; i < d.replies.size(); ++i) {
    if (d.replies[i] == "TM1/00") {
      REQUIRE(d.reply_lines[i].size() == 1);
      tm.push_back(*scip_decode(d.reply_lines[i][0]));
    }
  }
  CHECK(tm == std::vector<std::uint32_t>{3292603, 3292604, 3292605, 3292606, 3292607, 3292607,
                                         3292608, 3292609, 3292610, 3292611});
  REQUIRE(d.scans == 1);
  CHECK(d.scan_echo == "GD0000076001");
  CHECK(d.stamp_ms == 3293169);
  REQUIRE(d.range_mm.size() == 761);
  CHECK(d.intensity.empty());
  CHECK(sum(d.range_mm) == 1275747);
  CHECK(d.range_mm[0] == 353);
  CHECK(d.range_mm[760] == 403);
  CHECK(same(parse_bytewise(bytes), d));
  CHECK(all_splits_same(bytes, d));
}

TEST_CASE("URG-04LX capture: error codes below DMIN are kept as codes") {
  const auto bytes = footing::test::capture_stream("example_urg_04lx.logr");
  const Decoded d = parse_all(bytes);
  CHECK(d.faults == 0);
  REQUIRE(d.scans == 1);
  CHECK(d.scan_echo == "GD0044072501");
  CHECK(d.stamp_ms == 6968830);
  REQUIRE(d.range_mm.size() == 682);
  CHECK(sum(d.range_mm) == 656336);
  const auto codes = std::count_if(d.range_mm.begin(), d.range_mm.end(), [](auto r) { return r < 20; });
  CHECK(codes == 101);
  CHECK(d.range_mm[0] == 392);
  CHECK(d.range_mm[681] == 437);
  CHECK(same(parse_bytewise(bytes), d));
  CHECK(all_splits_same(bytes, d));
}

TEST_CASE("KEY:VALUE checksums are accepted with and without the ';'") {
  // "DMIN:23" sums to 455 (checksum "7"); with the ";" 514, checksum chr((514 & 63) + 48) = "2".
  const Decoded a = parse_all(bytes_of("PP\n00P\nDMIN:23;7\n\n"));
  const Decoded b = parse_all(bytes_of("PP\n00P\nDMIN:23;2\n\n"));
  const Decoded c = parse_all(bytes_of("PP\n00P\nDMIN:23;C\n\n"));
  CHECK(a.faults == 0);
  CHECK(b.faults == 0);
  REQUIRE(a.reply_lines.size() == 1);
  REQUIRE(b.reply_lines.size() == 1);
  CHECK(a.reply_lines[0] == std::vector<std::string>{"DMIN:23"});
  CHECK(b.reply_lines[0] == std::vector<std::string>{"DMIN:23"});
  CHECK(c.faults == 1);
  CHECK(c.replies.empty());
}

TEST_CASE("a bad or truncated line drops that block only, the next one parses") {
  const auto good = footing::test::capture_stream("example_utm_30lx.logr");
  const std::string s(good.begin(), good.end());
  const auto at = s.rfind("ME0000108001100");
  const std::string scan = s.substr(at);  // one full scan block, ends in "\n\n"
  REQUIRE(scan.size() == 6717);
  auto two = [&](std::string first) { return bytes_of(first + scan); };

  SECTION("bad checksum") {
    std::string bad = scan;
    const auto line3 = bad.find('\n', bad.find('\n', bad.find('\n') + 1) + 1) + 1;  // 1st data line
    bad[line3 + 64] = static_cast<char>(bad[line3 + 64] == '0' ? '1' : '0');
    ScipParser p;
    const Decoded d = parse_all(two(bad));
    CHECK(d.faults == 1);
    CHECK(d.scans == 1);
  }
  SECTION("flipped data byte") {
    std::string bad = scan;
    bad[1000] = static_cast<char>(bad[1000] ^ 0x04);
    const Decoded d = parse_all(two(bad));
    CHECK(d.faults == 1);
    CHECK(d.scans == 1);
    CHECK(d.range_mm.size() == 1081);
  }
  SECTION("high bit flip keeps the sum, but the character is out of range") {
    std::string bad = scan;
    bad[1000] = static_cast<char>(static_cast<unsigned char>(bad[1000]) ^ 0x40U);
    const Decoded d = parse_all(two(bad));
    CHECK(d.faults == 1);
    CHECK(d.scans == 1);
  }
  SECTION("truncated line") {
    std::string bad = scan;
    bad.erase(2000, 20);
    const Decoded d = parse_all(two(bad));
    CHECK(d.faults == 1);
    CHECK(d.scans == 1);
  }
  SECTION("block cut short") {
    std::string bad = scan.substr(0, 3000) + "\n\n";
    const Decoded d = parse_all(two(bad));
    CHECK(d.faults == 1);
    CHECK(d.scans == 1);
  }
  SECTION("garbage before a block") {
    const Decoded d = parse_all(two("0Kd00a0L000b\n99b\n\n\x01\x02\n\n"));
    CHECK(d.faults == 2);
    CHECK(d.scans == 1);
  }
  SECTION("overlong line") {
    const Decoded d = parse_all(two("VV\n00P\n" + std::string(500, 'A') + "\n\n"));
    CHECK(d.faults == 1);
    CHECK(d.scans == 1);
  }
}
