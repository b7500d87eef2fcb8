// A small JSON writer for Foxglove's JSON message encoding: appends to a caller's
// std::string, so a caller that keeps its buffer (clear(), not shrink) allocates only
// while the buffer grows to its largest message. Commas are placed by the writer; keys
// and values must alternate inside objects (the caller's job, checked by the tests that
// parse every message). Non-finite numbers have no JSON form and are written as 0 (and
// counted in non_finite()), so a message always parses.
#pragma once

#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

#include "footing/core/clock.hpp"

namespace footing::foxglove {

class JsonOut {
 public:
  explicit JsonOut(std::string& out) noexcept : out_(out) {}

  JsonOut& begin_object();
  JsonOut& end_object();
  JsonOut& begin_array();
  JsonOut& end_array();
  JsonOut& key(std::string_view k);  // the value follows
  JsonOut& string(std::string_view s);
  JsonOut& number(double v);  // shortest form that reads back as the same double
  JsonOut& integer(std::int64_t v);
  JsonOut& unsigned_integer(std::uint64_t v);
  JsonOut& boolean(bool v);
  JsonOut& null();  // JSON null: a value that is not known (never written as 0)
  JsonOut& base64(std::span<const std::byte> bytes);  // a string: RFC 4648 base64, padded
  // {"sec": s, "nsec": n} of a monotonic stamp (negative stamps are written as 0).
  JsonOut& time(Nanoseconds stamp_ns);

  [[nodiscard]] std::uint64_t non_finite() const noexcept { return non_finite_; }

 private:
  void separate();
  std::string& out_;
  bool first_ = true;  // no value yet in the innermost object or array
  bool after_key_ = false;
  std::uint64_t non_finite_ = 0;
};

// Base64 (RFC 4648, padded) of `bytes` appended to `out`.
void append_base64(std::string& out, std::span<const std::byte> bytes);

}  // namespace footing::foxglove
