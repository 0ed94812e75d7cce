#include "tests/support/allocation_counter.hpp"

#include <cstdlib>
#include <new>

// Replaces the global operator new/delete for the test executable that links this file.
// Counting is per thread and only while an AllocationCounter is alive on that thread, so
// GoogleTest's own bookkeeping and other threads do not disturb a measurement.
namespace {
thread_local int armed_depth = 0;
thread_local std::size_t allocation_count = 0;
thread_local std::size_t deallocation_count = 0;
thread_local std::size_t allocated_bytes = 0;

void* counted_allocate(std::size_t size, std::size_t alignment) {
  if (armed_depth > 0) {
    ++allocation_count;
    allocated_bytes += size;
  }
  if (size == 0) size = 1;
  void* p = nullptr;
  if (alignment > alignof(std::max_align_t)) {
    const std::size_t rounded = (size + alignment - 1) / alignment * alignment;
    p = std::aligned_alloc(alignment, rounded);
  } else {
    p = std::malloc(size);
  }
  if (p == nullptr) throw std::bad_alloc();
  return p;
}

void counted_free(void* p) noexcept {
  if (p != nullptr && armed_depth > 0) ++deallocation_count;
  std::free(p);
}
}  // namespace

void* operator new(std::size_t size) { return counted_allocate(size, 0); }
void* operator new[](std::size_t size) { return counted_allocate(size, 0); }
void* operator new(std::size_t size, std::align_val_t al) {
  return counted_allocate(size, static_cast<std::size_t>(al));
}
void* operator new[](std::size_t size, std::align_val_t al) {
  return counted_allocate(size, static_cast<std::size_t>(al));
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  try { return counted_allocate(size, 0); } catch (...) { return nullptr; }
}
void* operator new[](std::size_t size, const std::nothrow_t&) noexcept {
  try { return counted_allocate(size, 0); } catch (...) { return nullptr; }
}
void operator delete(void* p) noexcept { counted_free(p); }
void operator delete[](void* p) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t) noexcept { counted_free(p); }
void operator delete(void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::align_val_t) noexcept { counted_free(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { counted_free(p); }

namespace hitch::testing {

AllocationCounter::AllocationCounter() noexcept
    : start_allocations_(allocation_count),
      start_deallocations_(deallocation_count),
      start_bytes_(allocated_bytes) {
  ++armed_depth;
}

AllocationCounter::~AllocationCounter() { --armed_depth; }

std::size_t AllocationCounter::allocations() const noexcept {
  return allocation_count - start_allocations_;
}
std::size_t AllocationCounter::deallocations() const noexcept {
  return deallocation_count - start_deallocations_;
}
std::size_t AllocationCounter::bytes() const noexcept { return allocated_bytes - start_bytes_; }

}  // namespace hitch::testing
