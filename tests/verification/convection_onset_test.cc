// The onset of density-driven convection (pipelines/verify/convection_onset.cc): the first
// mode's growth at twice the critical Rayleigh number and its decay at half of it against
// linear stability, converging with dp, with c in range and the solute conserved.
#include "pipelines/verify/convection_onset.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/verification/verify_test_support.h"

using namespace geohazard;

namespace {

TEST(ConvectionOnset, TheFirstModeGrowsAndDecaysAtTheLinearStabilityRate) {
  const auto options = testing_support::verify_options("convection-onset");
  // The closed form: sigma H^2 / D = Ra / 2 - 2 pi^2.
  EXPECT_NEAR(pipelines::convection_growth_rate(4 * M_PI * M_PI, 1e-6, 1), 0, 1e-20);
  EXPECT_NEAR(pipelines::convection_growth_rate(8 * M_PI * M_PI, 1e-6, 1), 2 * M_PI * M_PI * 1e-6,
              1e-18);
  for (const double factor : {2.0, 0.5}) {
    const auto coarse = pipelines::run_convection_onset_level(options, 0, factor);
    const auto fine = pipelines::run_convection_onset_level(options, 1, factor);
    // Measured, of the rate's scale 2 pi^2 D / H^2: at 2 Ra_c 1.30 and 0.32 %, at Ra_c / 2
    // 0.66 and 0.17 % (order 2).
    EXPECT_GT(fine.sigma * coarse.sigma, 0);
    EXPECT_EQ(fine.sigma > 0, factor > 1) << "the mode must grow above Ra_c and decay below";
    EXPECT_LT(fine.result.error, 0.006) << factor;
    EXPECT_LT(fine.result.error, 0.4 * coarse.result.error) << factor;
    for (const auto* l : {&coarse, &fine}) {
      // A clean exponential over the window (measured at most 1.7e-5): no other mode mixes in.
      EXPECT_LT(l->fit_residual, 1e-3);
      EXPECT_GE(l->c_min, 0.0);
      EXPECT_LE(l->c_max, 1.0);
      EXPECT_LT(l->balance_error, 1e-10);
    }
  }
}

}  // namespace
