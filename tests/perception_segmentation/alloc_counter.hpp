// Counts global operator new calls (alloc_counter.cpp replaces it for the whole test
// program), so tests can check that a real-time call allocates nothing.
#pragma once

#include <atomic>
#include <cstddef>

namespace footing::test {
extern std::atomic<std::size_t> g_allocations;
#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kCountsAllocations = false;
#else
inline constexpr bool kCountsAllocations = true;
#endif
}
