// Griffiths & Lane's slope carried from its FEM state into SPH: with its own strength it stands,
// with the strength divided by 1.3 times its factor of safety it fails and runs out.
#include <gtest/gtest.h>

#include "tests/verification/verify_test_support.h"

#include "pipelines/verify/coupled_slope.h"

using namespace geohazard::pipelines;

TEST(CoupledSlope, StandsWithItsStrengthAndRunsOutBelowIt) {
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-slope");
  const double H = 10;
  const CoupledSlopeRun standing = run_coupled_slope(options, 0, 1.0);
  // Standing: the mapped slope moves by millimetres (measured 3 mm at dp = 0.5 m), against
  // metres when it fails; the bound is 1 % of H.
  EXPECT_LT(standing.max_displacement, 0.01 * H);
  EXPECT_LE(standing.deposit_runout, 0.0);
  // One law in both stages: the mapped state lies inside the SPH Mohr-Coulomb surface, apart
  // from the interpolation of the FEM's plastic points (measured 6.6e-4 of the stress scale; the
  // plane-strain Drucker-Prager cone of the same c', phi' leaves it 3.6e-2 outside).
  EXPECT_LT(standing.initial_yield_excess, 5e-3);
  const CoupledSlopeRun failing = run_coupled_slope(options, 0, 1.3 * 1.371);
  // Failing: the mass runs past the toe by a distance of the order of H (3-4.5 m at dp = 0.5 and
  // 0.25 m), and comes to rest within the 8 s of the run.
  EXPECT_GT(failing.deposit_runout, 0.1 * H);
  EXPECT_LT(failing.furthest_runout, 2.0 * H);
  EXPECT_GT(failing.max_displacement, 0.2 * H);
  EXPECT_LT(failing.max_speed, 0.1);
}
