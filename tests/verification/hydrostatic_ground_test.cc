// Water at rest over ground of any shape, at the coarsest verification level (dp = 0.05 m):
// a 30 degree incline with a crest, and a concave circular bowl, both as wall lines.
#include <gtest/gtest.h>

#include <cmath>

#include "pipelines/verify/hydrostatic.h"

using namespace geohazard::pipelines;

class HydrostaticGround : public testing::TestWithParam<const char*> {};

TEST_P(HydrostaticGround, PressureEqualsRhoGDepthBelowTheSettledSurface) {
  VerifyOptions options;
  options.output_dir = testing::TempDir() + "/hydrostatic-ground";
  options.scenes_dir = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes";
  const GroundLevel l = run_hydrostatic_ground_level(options, GetParam(), 0);
  // The target: within 1.5 % below the top two particle layers (measured at this level:
  // 1.28 % on both grounds, the lattice term of the flat tank's 1.26 %).
  EXPECT_LT(l.result.error, 0.015);
  // At rest: the residual speed after 2 s is far below the free-fall speed sqrt(2 g H).
  EXPECT_LT(l.max_speed, 1e-2 * std::sqrt(2 * 9.81 * 1.0));
  // The water neither lost particles nor drained: the settled surface is the filled level
  // (1 m over the incline, 0.8 m in the bowl) within a quarter spacing.
  const double level = std::string(GetParam()) == "hydrostatic-incline" ? 1.0 : 0.8;
  EXPECT_NEAR(l.surface, level, 0.25 * l.result.dp);
}

INSTANTIATE_TEST_SUITE_P(Grounds, HydrostaticGround,
                         testing::Values("hydrostatic-incline", "hydrostatic-bowl"));
