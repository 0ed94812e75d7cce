#include "framework/checksum/crc32.hpp"

#include <gtest/gtest.h>

namespace hitch::checksum {
namespace {

TEST(Crc32Test, MatchesTheStandardCheckValue) {
  EXPECT_EQ(crc32("123456789"), 0xCBF43926U);
  EXPECT_EQ(crc32(""), 0U);
  // Incremental equals one pass.
  const std::uint32_t first = crc32_update(0, "12345", 5);
  EXPECT_EQ(crc32_update(first, "6789", 4), 0xCBF43926U);
}

}  // namespace
}  // namespace hitch::checksum
