// A soil block on a 30 degree incline with Coulomb friction at its base (a wall line): it slides
// with the rigid block's acceleration or holds, against g (sin 30 - cos 30 tan delta).
#include "pipelines/verify/soil_incline.h"

#include <gtest/gtest.h>

#include <cmath>

#include "verify_test_support.h"

using namespace geohazard::pipelines;

TEST(SoilIncline, ABlockOnATwentyDegreeBaseSlidesWithTheRigidBlocksAcceleration) {
  // g (sin 30 - cos 30 tan 20) = 1.813 m/s2 within 2 % (both ways) at dp = 0.02 and 0.01 m
  // (measured 0.24 % and 0.19 % above). The friction takes the whole tangential reaction of the
  // wall; with the wall's pair forces left beside it the block ran 10 % faster, and with the
  // earlier per-particle law it was held back by 70-87 %.
  for (int level : {0, 1}) {
    const InclineRun r =
        run_soil_incline(geohazard::testing_support::verify_options("soil-incline"), level, 20);
    EXPECT_NEAR(r.acceleration / r.expected, 1.0, 0.02) << "level " << level;
  }
}

TEST(SoilIncline, ABlockOnAThirtyFiveDegreeBaseHolds) {
  // Static friction: the block's mean speed at the end stays below 1 % of the 0.725 m/s a
  // 20-degree base gives it (measured 0.09 % and 0.12 %).
  for (int level : {0, 1}) {
    const InclineRun r =
        run_soil_incline(geohazard::testing_support::verify_options("soil-incline"), level, 35);
    EXPECT_LT(r.result.error, 0.01) << "level " << level << ", final speed " << r.final_speed;
  }
}
