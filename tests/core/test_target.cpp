// Says which CPU the test binary was built for, so a cross build's ctest log shows the
// tests really ran on the target architecture (under qemu-user; scripts/test looks for
// "running as aarch64"), and checks that this is the architecture CMake was configured
// for: a cross preset whose toolchain silently fell back to the host compiler fails here.
#include <catch2/catch.hpp>

#include <cstddef>
#include <cstdio>
#include <string_view>

namespace {
constexpr std::string_view kTargetArch =
#if defined(__aarch64__)
    "aarch64";
#elif defined(__arm__)
    "arm";
#elif defined(__x86_64__)
    "x86_64";
#else
    "other";
#endif
}  // namespace

TEST_CASE("target architecture") {
  std::printf("footing tests running as %.*s, pointer size %zu\n", static_cast<int>(kTargetArch.size()),
              kTargetArch.data(), sizeof(void*));
  // FOOTING_CONFIGURED_ARCH is CMAKE_SYSTEM_PROCESSOR, named as above (tests/core/CMakeLists.txt).
  CHECK(kTargetArch == std::string_view(FOOTING_CONFIGURED_ARCH));
  // The data model the code's width-sensitive parts are written for: armhf is ILP32
  // (size_t is 32 bits there), aarch64 and x86_64 are LP64.
  const std::size_t expected_pointer_bytes = kTargetArch == "arm" ? 4 : 8;
  if (kTargetArch != "other") {
    CHECK(sizeof(void*) == expected_pointer_bytes);
    CHECK(sizeof(std::size_t) == expected_pointer_bytes);
    CHECK(sizeof(long) == expected_pointer_bytes);
  }
}
