// Waits for a condition another thread brings about (a server's thread, the loop's
// viewer), bounded so a hung thread fails the test instead of hanging it. Not a timed
// assertion: only the condition is checked; the deadline is generous (sanitizers, a
// loaded machine).
#pragma once

#include <chrono>
#include <thread>

namespace footing::test {

template <typename F>
bool eventually(F&& condition, std::chrono::seconds limit = std::chrono::seconds(60)) {
  const auto deadline = std::chrono::steady_clock::now() + limit;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::yield();
  }
  return true;
}

}  // namespace footing::test
