// K0 column at the two coarsest levels (10 and 40 cells): stresses of gravity loading and of the
// K0 procedure against the linear closed form, and the top settlement rho g H^2 / (2 M).
#include <gtest/gtest.h>

#include "../mpi_environment.h"
#include "fem_init/fem_stage.h"
#include "pipelines/verify/geostatic.h"

using namespace geohazard::pipelines;

namespace {
const auto* mpi_environment =
    testing::AddGlobalTestEnvironment(new geohazard::testing_support::MpiEnvironment);
}  // namespace

TEST(K0Column, StressesMatchTheLinearClosedFormTo1e8) {
  VerifyOptions options;
  options.output_dir = testing::TempDir() + "/fem-k0-column";
  options.scenes_dir = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes";
  for (int level = 0; level < 2; ++level) {
    const K0ColumnLevel l = run_k0_column_level(options, level);
    // The target: 1e-8 relative. Degree-2 elements hold the exact (linear) stress, so
    // what remains is the CG tolerance of 1e-12 and round-off.
    EXPECT_LT(l.gravity_error, 1e-8) << "level " << level;
    EXPECT_LT(l.k0_error, 1e-8) << "level " << level;
    // The K0 procedure's error above is its closed form against the same closed form (0 to
    // round-off); the check that can fail is against the independent gravity loading.
    EXPECT_LT(l.k0_vs_gravity, 1e-8) << "level " << level;
    EXPECT_LT(l.settlement_error, 1e-8) << "level " << level;
  }
}
