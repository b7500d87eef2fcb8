// Counts heap allocations through the global operator new (replaced in
// alloc_counter.cpp, a separate file so that the compiler cannot see new and delete
// together and flag the malloc/free pair).
#pragma once

namespace footing::intensity::test {

// False in sanitizer builds, where the global operator new is not replaced.
bool allocation_counting_available() noexcept;
void start_counting_allocations() noexcept;
// Stops counting and returns the number of allocations since the start.
long stop_counting_allocations() noexcept;

}  // namespace footing::intensity::test
