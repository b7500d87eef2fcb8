#include "alloc_counter.hpp"

#include <cstdlib>
#include <new>

namespace footing::test {
std::atomic<std::size_t> g_allocations{0};
}

// AddressSanitizer has its own operator new/delete pair and reports a mismatch when some
// memory goes through ours and some through its own: under ASan nothing is replaced and
// the allocation tests skip their checks (kCountsAllocations is false).
#if !defined(__SANITIZE_ADDRESS__)
void* operator new(std::size_t n) {
  footing::test::g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
#endif
