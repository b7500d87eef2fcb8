// Says which CPU the test binary was built for, so a cross build's ctest log shows the
// tests really ran on the target architecture (under qemu-user).
#include <catch2/catch.hpp>

#include <cstdio>

namespace {
constexpr const char* kTargetArch =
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
  std::printf("footing tests running as %s, pointer size %zu\n", kTargetArch, sizeof(void*));
  CHECK(sizeof(void*) >= 4);
}
