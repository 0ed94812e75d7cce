#include "hil/plant/normal_sampler.hpp"

#include <gtest/gtest.h>

namespace hitch::hil {
namespace {

TEST(NormalSamplerTest, SameSeedSameSequenceOtherSeedOther) {
  NormalSampler a(42);
  NormalSampler b(42);
  NormalSampler c(43);
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const double x = a.standard();
    EXPECT_EQ(x, b.standard());
    differs = differs || x != c.standard();
  }
  EXPECT_TRUE(differs);
}

TEST(NormalSamplerTest, HasUnitVarianceAndZeroMean) {
  NormalSampler n(1);
  double sum = 0.0;
  double sum_sq = 0.0;
  constexpr int kDraws = 100000;
  for (int i = 0; i < kDraws; ++i) {
    const double x = n.standard();
    sum += x;
    sum_sq += x * x;
  }
  EXPECT_NEAR(sum / kDraws, 0.0, 0.01);
  EXPECT_NEAR(sum_sq / kDraws, 1.0, 0.02);
}

}  // namespace
}  // namespace hitch::hil
