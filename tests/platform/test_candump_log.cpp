#include <catch2/catch.hpp>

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
