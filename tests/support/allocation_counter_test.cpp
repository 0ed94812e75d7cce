#include "tests/support/allocation_counter.hpp"

#include <gtest/gtest.h>

#include <memory>
#include <vector>

namespace hitch::testing {
namespace {

TEST(AllocationCounterTest, CountsEachHeapAllocationWhileArmed) {
  AllocationCounter counter;
  auto one = std::make_unique<int>(1);
  std::vector<double> many(100);
  EXPECT_EQ(counter.allocations(), 2u);
  EXPECT_GE(counter.bytes(), sizeof(int) + 100 * sizeof(double));
}

TEST(AllocationCounterTest, StackWorkCountsNothing) {
  AllocationCounter counter;
  double sum = 0;
  for (int i = 0; i < 10; ++i) sum += i;
  EXPECT_EQ(sum, 45.0);
  EXPECT_EQ(counter.allocations(), 0u);
}

TEST(AllocationCounterTest, AllocationsBeforeArmingAreNotCounted) {
  auto before = std::make_unique<int>(1);
  AllocationCounter counter;
  EXPECT_EQ(counter.allocations(), 0u);
}

}  // namespace
}  // namespace hitch::testing
