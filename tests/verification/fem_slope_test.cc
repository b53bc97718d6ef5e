// Griffiths & Lane (1999), Example 1, on the coarsest mesh (2 m elements, 290 cells): the factor
// of safety by strength reduction against the published 1.4.
#include <gtest/gtest.h>

#include "../mpi_environment.h"
#include "fem_init/fem_stage.h"
#include "pipelines/verify/slope_stability.h"

using namespace geohazard::pipelines;

namespace {
const auto* mpi_environment =
    testing::AddGlobalTestEnvironment(new geohazard::testing_support::MpiEnvironment);
}  // namespace

TEST(FemSlope, GriffithsLaneExampleOneFactorOfSafety) {
  VerifyOptions options;
  options.output_dir = testing::TempDir() + "/fem-slope";
  options.scenes_dir = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes";
  const SlopeLevel l = run_fem_slope_level(options, 0);
  ASSERT_TRUE(l.bracketed);
  // The tolerance for the finest mesh, 1.4 +- 0.03, holds here already (measured
  // 1.410); the bisection's own bracket is 0.01 wide.
  EXPECT_NEAR(l.fos, 1.4, 0.03);
  EXPECT_LE(l.failed_factor - l.stable_factor, 0.01 + 1e-12);
}
