// DetailedError: the start-up paths' one error type (core/detailed_error.hpp).
#include <catch2/catch.hpp>

#include "footing/core/detailed_error.hpp"

using footing::Detailed;
using footing::DetailedError;
using footing::Error;

namespace {

Detailed<int> parse_width(int w) {
  if (w < 16) return footing::fail(Error::invalid_argument, "camera.width: " + std::to_string(w) + " is below 16");
  return w;
}

}  // namespace

TEST_CASE("DetailedError: fail() carries the code and the message", "[core][detailed_error]") {
  const auto good = parse_width(640);
  REQUIRE(good.has_value());
  CHECK(*good == 640);
  const auto bad = parse_width(4);
  REQUIRE_FALSE(bad.has_value());
  CHECK(bad.error().code == Error::invalid_argument);
  CHECK(bad.error().message == "camera.width: 4 is below 16");
}

TEST_CASE("DetailedError: prefixed() puts the context in front and keeps the code", "[core][detailed_error]") {
  const DetailedError e = footing::prefixed("robot.yaml", DetailedError{Error::parse_error, "line 3: not a number"});
  CHECK(e.code == Error::parse_error);
  CHECK(e.message == "robot.yaml: line 3: not a number");
  CHECK(footing::prefixed("perception.model_file", e).message ==
        "perception.model_file: robot.yaml: line 3: not a number");
}

TEST_CASE("DetailedError: a Detailed<void> success has no error", "[core][detailed_error]") {
  const Detailed<void> ok{};
  CHECK(ok.has_value());
  const Detailed<void> no = footing::fail(Error::io_error, "/dev/video0: cannot open");
  REQUIRE_FALSE(no.has_value());
  CHECK(no.error().code == Error::io_error);
}
