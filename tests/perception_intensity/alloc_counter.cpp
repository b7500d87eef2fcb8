// Global operator new/delete replacements that count allocations while enabled.
#include "alloc_counter.hpp"

#include <atomic>
#include <cstdlib>
#include <new>

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};
}  // namespace

// AddressSanitizer keeps its own operator new and refuses to see its memory released by
// free(), so under ASan nothing is replaced and counting is reported as unavailable.
#if defined(__SANITIZE_ADDRESS__)
#define FOOTING_COUNT_ALLOCATIONS 0
#else
#define FOOTING_COUNT_ALLOCATIONS 1
#endif

#if FOOTING_COUNT_ALLOCATIONS
void* operator new(std::size_t n) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
#endif

namespace footing::intensity::test {

bool allocation_counting_available() noexcept { return FOOTING_COUNT_ALLOCATIONS != 0; }

void start_counting_allocations() noexcept {
  g_allocations = 0;
  g_counting = true;
}

long stop_counting_allocations() noexcept {
  g_counting = false;
  return g_allocations.load();
}

}  // namespace footing::intensity::test
