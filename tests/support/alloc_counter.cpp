#include "alloc_counter.hpp"

#include <cstddef>
#include <cstdlib>
#include <new>

namespace {

struct ThreadCounts {
  bool active = false;
  std::uint64_t allocations = 0;
  std::uint64_t deallocations = 0;
  std::uint64_t bytes = 0;
};

// constinit thread_local POD: no dynamic initialisation, so it is safe to touch from
// inside operator new on any thread, at any time.
constinit thread_local ThreadCounts t_counts{};

void* counted_alloc(std::size_t size, std::size_t align) {
  if (t_counts.active) {
    ++t_counts.allocations;
    t_counts.bytes += size;
  }
  if (size == 0) size = 1;
  void* p = nullptr;
  if (align <= alignof(std::max_align_t)) {
    p = std::malloc(size);
  } else {
    const std::size_t rounded = (size + align - 1) / align * align;
    p = std::aligned_alloc(align, rounded);
  }
  return p;
}

void counted_free(void* p) noexcept {
  if (p == nullptr) return;
  if (t_counts.active) ++t_counts.deallocations;
  std::free(p);
}

}  // namespace

void* operator new(std::size_t size) {
  void* p = counted_alloc(size, alignof(std::max_align_t));
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size) { return ::operator new(size); }
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  return counted_alloc(size, alignof(std::max_align_t));
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  return counted_alloc(size, alignof(std::max_align_t));
}
void* operator new(std::size_t size, std::align_val_t align) {
  void* p = counted_alloc(size, static_cast<std::size_t>(align));
  if (p == nullptr) throw std::bad_alloc();
  return p;
}
void* operator new[](std::size_t size, std::align_val_t align) { return ::operator new(size, align); }
void* operator new(std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return counted_alloc(size, static_cast<std::size_t>(align));
}
void* operator new[](std::size_t size, std::align_val_t align, const std::nothrow_t&) noexcept {
  return counted_alloc(size, static_cast<std::size_t>(align));
}

void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { counted_free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { counted_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }
void operator delete(void* p, std::align_val_t, const std::nothrow_t&) noexcept { counted_free(p); }
void operator delete[](void* p, std::align_val_t, const std::nothrow_t&) noexcept { counted_free(p); }

namespace footing::test {

AllocationCounter::AllocationCounter() noexcept {
  mark();
  t_counts.active = true;
}
AllocationCounter::~AllocationCounter() { t_counts.active = false; }
void AllocationCounter::mark() noexcept {
  t_counts.allocations = 0;
  t_counts.deallocations = 0;
  t_counts.bytes = 0;
}
std::uint64_t AllocationCounter::allocations() const noexcept { return t_counts.allocations; }
std::uint64_t AllocationCounter::deallocations() const noexcept { return t_counts.deallocations; }
std::uint64_t AllocationCounter::bytes() const noexcept { return t_counts.bytes; }

}  // namespace footing::test
