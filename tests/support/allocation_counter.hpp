#pragma once
// Counts heap allocations made by the calling thread while a scope is armed, so tests can
// prove that the control path (a solver's preparation and feedback, a scheduler tick, a
// driver's parse) never touches the heap after initialisation.
#include <cstddef>

namespace hitch::testing {

class AllocationCounter {
 public:
  AllocationCounter() noexcept;   // arms counting on this thread
  ~AllocationCounter();           // disarms
  AllocationCounter(const AllocationCounter&) = delete;
  AllocationCounter& operator=(const AllocationCounter&) = delete;

  std::size_t allocations() const noexcept;    // operator new / malloc-family calls so far
  std::size_t deallocations() const noexcept;
  std::size_t bytes() const noexcept;

 private:
  std::size_t start_allocations_;
  std::size_t start_deallocations_;
  std::size_t start_bytes_;
};

}  // namespace hitch::testing
