// A granular slide into a water layer at the coarsest verification level (dp = 0.02 m): the
// soil and water bodies exchange energy through the water:soil interaction without creating
// any, and the slide reaches the water in the range of Heller & Hager's (2010) experiments, so
// that the wave-amplitude comparison of `geohazard verify slide-into-water` is within the
// domain of their fit, and the first wave's largest amplitude lies within 30 % of it.
#include <gtest/gtest.h>

#include "pipelines/verify/slide_into_water.h"
#include "verify_test_support.h"

using namespace geohazard::pipelines;

TEST(SlideIntoWater, TheBodiesExchangeEnergyAndTheWaveMeetsHellerAndHagersFit) {
  const SlideLevel l =
      run_slide_into_water_level(geohazard::testing_support::verify_options("slide-into-water"), 0);
  // Energy conservation: the mechanical energy of both bodies never rises above its initial
  // value by more than 1 % of the slide's potential energy (the pair terms exchange energy,
  // viscosity and friction dissipate it), and by the end the slide has come to rest, having
  // given up a part of it.
  EXPECT_LT(l.energy_rise, 0.01);
  EXPECT_LT(l.energy_left, -0.05);
  // The slide hit the water, and its impact parameters lie in the ranges of Heller & Hager's
  // experiments: F 0.86-6.83, S 0.09-1.64, M 0.11-10.02.
  EXPECT_GT(l.impact_time, 0.1);
  EXPECT_GT(l.F, 0.86);
  EXPECT_LT(l.F, 6.83);
  EXPECT_GT(l.S, 0.09);
  EXPECT_LT(l.S, 1.64);
  EXPECT_GT(l.M, 0.11);
  EXPECT_LT(l.M, 10.02);
  // The wave was measured past the slide's deposit, and its largest first crest lies within
  // 30 % of a_M = (4/9) P^(4/5) h (both ways; measured 6.2 % below, with the ramp's normal
  // force relaxed over 0.02 s and separation; 13.9 % above without separation, 49 % above
  // under plain Coulomb friction).
  EXPECT_GT(l.measured, 0.0);
  EXPECT_GE(l.measured_at, 2.0);
  EXPECT_NEAR(l.measured / l.predicted, 1.0, 0.30)
      << "a_M " << l.measured << " m against " << l.predicted << " m";
}
