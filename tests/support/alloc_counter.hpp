// Test-only, the tests' one allocation counter: counts heap allocations made by the
// calling thread. Linking the library footing_test_alloc_counter (tests/CMakeLists.txt)
// replaces the global operator new/delete (every form) with versions that call
// malloc/free and count, per thread, while counting is on. Because every form is
// replaced, AddressSanitizer only ever sees malloc/free pairs, so the counts hold in the
// asan preset too.
//
//   AllocationCounter counter;        // starts counting on this thread
//   run_cycle();
//   REQUIRE(counter.allocations() == 0);
//
// Only `operator new` is seen: code that calls malloc directly is not counted.
#pragma once

#include <cstdint>

namespace footing::test {

class AllocationCounter {
 public:
  AllocationCounter() noexcept;   // mark(): counting on, counts zeroed
  ~AllocationCounter();           // counting off
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  void mark() noexcept;           // zero the counts
  [[nodiscard]] std::uint64_t allocations() const noexcept;    // operator new calls since mark()
  [[nodiscard]] std::uint64_t deallocations() const noexcept;  // operator delete calls since mark()
  [[nodiscard]] std::uint64_t bytes() const noexcept;          // bytes requested since mark()
};

}  // namespace footing::test
