#include <catch2/catch.hpp>

#include <cstdint>
#include <limits>
#include <string>

#include "footing/core/time_math.hpp"
#include "footing/platform/candump_log.hpp"

using footing::platform::format_candump_line;
using footing::platform::parse_candump_line;

TEST_CASE("candump lines round-trip") {
  footing::hal::CanFrame f;
  f.id = 0x123;
  f.len = 4;
  f.data[0] = 0xDE; f.data[1] = 0xAD; f.data[2] = 0xBE; f.data[3] = 0xEF;
  const auto line = format_candump_line(f, "vcan0", 1'436'509'052'249'713'123);
  CHECK(line == "(1436509052.249713) vcan0 123#DEADBEEF");
  auto r = parse_candump_line(line + "\n");
  REQUIRE(r.has_value());
  CHECK(r->iface == "vcan0");
  CHECK(r->stamp_ns == 1'436'509'052'249'713'000);
  CHECK(r->frame.id == 0x123);
  CHECK(r->frame.len == 4);
  CHECK(r->frame.data[3] == 0xEF);
  CHECK_FALSE(r->frame.extended);
}

TEST_CASE("candump extended, FD, error and empty frames") {
  auto ext = parse_candump_line("(0.000001) can0 1F334455#0011");
  REQUIRE(ext.has_value());
  CHECK(ext->frame.extended);
  CHECK(ext->frame.id == 0x1F334455U);
  CHECK(ext->stamp_ns == 1'000);

  auto fd = parse_candump_line("(1.000000) can0 123##1" + std::string(24, 'A'));
  REQUIRE(fd.has_value());
  CHECK(fd->frame.fd);
  CHECK(fd->frame.len == 12);

  auto err = parse_candump_line("(1.000000) can0 20000040#0000000000000000");
  REQUIRE(err.has_value());
  CHECK(err->frame.error_frame);
  CHECK(err->frame.id == 0x40);
  CHECK(format_candump_line(err->frame, "can0", err->stamp_ns) == "(1.000000) can0 20000040#0000000000000000");

  auto empty = parse_candump_line("(2.500000) can0 7FF#");
  REQUIRE(empty.has_value());
  CHECK(empty->frame.len == 0);
  CHECK(empty->frame.id == 0x7FF);
}

TEST_CASE("malformed candump lines are refused") {
  for (const char* bad : {"", "1.000000 can0 123#00", "(1.0) can0 123#00", "(1.000000)can0 123#00",
                          "(1.000000) can0 1234#00", "(1.000000) can0 123#0", "(1.000000) can0 800#00",
                          "(1.000000) can0 123#001122334455667788", "(1.000000) can0 12G#00",
                          "(1.000000) can0 123##1" "00112233445566778899"}) {
    INFO(bad);
    CHECK_FALSE(parse_candump_line(bad).has_value());
  }
}

// Issue 18: the stamp field came from outside and was multiplied by 1e9 unchecked.
TEST_CASE("candump stamps are range-checked, never overflow and never read as 0") {
  using footing::Error;
  const auto stamp_error = [](const std::string& stamp) {
    auto r = parse_candump_line("(" + stamp + ") can0 123#00");
    return r ? std::string("ok") : std::string(footing::to_string(r.error()));
  };
  // seconds * 1e9 overflowed int64 from 9223372037 s on (UB), and a field too long for
  // from_chars was silently 0.
  CHECK(stamp_error("9223372037.000000") == "out_of_range");
  CHECK(stamp_error("9223372036.854775") == "out_of_range");
  CHECK(stamp_error("99999999999999999999999999.000000") == "out_of_range");
  CHECK(stamp_error("4000000001.000000") == "out_of_range");
  // Signs, blanks and short or long microsecond fields are not candump's format.
  for (const char* bad : {"1.-00001", "1.+00001", "-1.000000", "+1.000000", " 1.000000", "1.00000 ",
                          "1.0000001", "1.00001", ".000000", "1.00000a", "0x1.000000"}) {
    INFO(bad);
    CHECK(stamp_error(bad) == "parse_error");
  }
  // The largest accepted stamp, and leading zeros (still a number of seconds).
  auto max = parse_candump_line("(4000000000.000000) can0 123#00");
  REQUIRE(max.has_value());
  CHECK(max->stamp_ns == footing::kMaxStampNs);
  auto zeros = parse_candump_line("(000000000000000000001.000002) can0 123#00");
  REQUIRE(zeros.has_value());
  CHECK(zeros->stamp_ns == 1'000'002'000);
}

TEST_CASE("a negative stamp is formatted as 0, never with a signed microsecond field") {
  footing::hal::CanFrame f;
  f.id = 0x123;
  CHECK(format_candump_line(f, "can0", -1'000).starts_with("(0.000000) "));
  CHECK(format_candump_line(f, "can0", std::numeric_limits<std::int64_t>::min()).starts_with("(0.000000) "));
  CHECK(parse_candump_line(format_candump_line(f, "can0", -5)).has_value());
}
