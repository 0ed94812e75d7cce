#include "hil/plant/slip_field.hpp"

#include <gtest/gtest.h>

namespace hitch::hil {
namespace {

SlipFieldConfig flat() {
  SlipFieldConfig c;
  c.undulation_amplitude = 0.0;
  c.mu_loss_per_mps = 0.0;
  c.side_slip_loss_per_mps = 0.0;
  return c;
}

TEST(SlipFieldTest, PatchIsEnteredOverItsRamp) {
  SlipFieldConfig c = flat();
  c.patches.push_back({10.0, 20.0, 0.5, std::nullopt, std::nullopt, std::nullopt, std::nullopt});
  EXPECT_DOUBLE_EQ(slips_at(c, 9.0, 1.0).mu, 0.9);
  EXPECT_DOUBLE_EQ(slips_at(c, 10.0, 1.0).mu, 0.7);  // half-way through the 1 m ramp
  EXPECT_DOUBLE_EQ(slips_at(c, 15.0, 1.0).mu, 0.5);
  EXPECT_DOUBLE_EQ(slips_at(c, 15.0, 1.0).kappa, 0.9);  // absent in the patch: unchanged
  EXPECT_DOUBLE_EQ(slips_at(c, 21.0, 1.0).mu, 0.9);
}

TEST(SlipFieldTest, SlipGrowsWithSpeed) {
  SlipFieldConfig c = flat();
  c.mu_loss_per_mps = 0.05;
  EXPECT_DOUBLE_EQ(slips_at(c, 0.0, 0.0).mu, 0.9);
  EXPECT_DOUBLE_EQ(slips_at(c, 0.0, 2.0).mu, 0.8);
}

TEST(SlipFieldTest, UndulatesAlongThePath) {
  SlipFieldConfig c = flat();
  c.undulation_amplitude = 0.02;
  c.undulation_wavelength_m = 8.0;
  EXPECT_NEAR(slips_at(c, 2.0, 0.0).mu, 0.92, 1e-12);  // a quarter wavelength: the crest
  EXPECT_NEAR(slips_at(c, 6.0, 0.0).mu, 0.88, 1e-12);
}

TEST(SlipFieldTest, StaysInsideThePapersBounds) {
  SlipFieldConfig c = flat();
  c.mu = 0.3;
  c.mu_loss_per_mps = 0.5;
  EXPECT_DOUBLE_EQ(slips_at(c, 0.0, 3.0).mu, 0.25);
}

}  // namespace
}  // namespace hitch::hil
