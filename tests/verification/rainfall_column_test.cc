// Steady rain on an unsaturated column (two-phase soil with Gardner's retention) at the two
// coarsest verification levels, and the water balance of the column closed at its base.
#include "pipelines/verify/rainfall_column.h"

#include <gtest/gtest.h>

#include <cmath>

#include "verify_test_support.h"

using namespace geohazard::pipelines;

TEST(RainfallColumn, TheClosedFormIsTheTabulatedSteadyInfiltration) {
  // The top of the 10 m column of gardner-column.prm, r/K_s = 0.1: ln(0.1 + 0.9 e^-10).
  EXPECT_NEAR(gardner_steady_head(10, 0.1, 1), -2.302177, 1e-6);
  EXPECT_NEAR(gardner_steady_head(0, 0.1, 1), 0.0, 1e-15);
  // Far above the table the flow is gravity-driven: k_rel = r/K_s.
  EXPECT_NEAR(gardner_steady_head(40, 0.1, 1), std::log(0.1), 1e-12);
}

TEST(RainfallColumn, AColumnClosedAtItsBaseTakesInExactlyTheRainThatFalls) {
  // The flow's pair sums and the walls' ghosts conserve water: what the soil holds grows by
  // r b t (0.1 m2/m in 2 s); the skeleton's volume change, which the water content follows
  // at a fixed porosity, accounts for a few 1e-5 of it.
  const ClosedColumnBalance b = run_closed_rainfall_column(
      geohazard::testing_support::verify_options("rainfall-closed"), 0, 2.0);
  EXPECT_NEAR(b.rain, 0.1, 1e-12);
  EXPECT_NEAR(b.gain / b.rain, 1.0, 1e-3);
}

TEST(RainfallColumn, SteadyRainGivesTheClosedFormAndTheFemStagesProfile) {
  // The target: the pressure-head profile within 2 % of |psi_top| of the FEM stage's
  // (measured 0.19 and 0.056 %), here also of the closed form (0.21 and 0.055 %), at a steady
  // state (changing by less than 1e-3 of |psi_top| over the last 2 s), converging with dp.
  const auto options = geohazard::testing_support::verify_options("rainfall-column");
  const std::vector<double> fem = rainfall_column_fem_heads(options);
  ASSERT_GT(fem.size(), 30u);
  const RainfallColumnLevel coarse = run_rainfall_column_level(options, 0, fem);
  const RainfallColumnLevel fine = run_rainfall_column_level(options, 1, fem);
  for (const RainfallColumnLevel* l : {&coarse, &fine}) {
    EXPECT_LT(l->result.error, 0.02);
    EXPECT_LT(l->fem_difference, 0.02);
    EXPECT_LT(l->steady_change, 1e-3);
    EXPECT_TRUE(l->result.passed);
    EXPECT_NEAR(l->psi_top, l->psi_top_exact, 0.02 * std::abs(l->psi_top_exact));
    // Steady, the drained base lets out the rain that falls (measured 0.99981 at dp = 0.25 m).
    EXPECT_NEAR(l->discharge_ratio, 1.0, 1e-3);
  }
  EXPECT_LT(fine.result.error, 0.5 * coarse.result.error);
}

TEST(RainfallColumn, AVanGenuchtenColumnGivesTheFemStagesProfile) {
  // The same column with van Genuchten's soil (g_a = 1 1/m, g_n = 2), whose capacity falls to 0
  // at saturation: against the FEM stage's steady seepage with the same law, within 2 % of
  // |psi_top| at dp = 0.25 m (measured 1.34 %; 0.38 % at 0.125 m), and steady.
  const auto options = geohazard::testing_support::verify_options("rainfall-column-vg");
  const std::vector<double> fem = rainfall_column_fem_heads(options, RainfallSoil::van_genuchten);
  const RainfallColumnLevel l =
      run_rainfall_column_level(options, 0, fem, RainfallSoil::van_genuchten);
  EXPECT_LT(l.result.error, 0.02);
  EXPECT_EQ(l.result.error, l.fem_difference);
  EXPECT_LT(l.steady_change, 1e-3);
  EXPECT_NEAR(l.discharge_ratio, 1.0, 1e-3);  // measured 0.99973
  EXPECT_TRUE(l.result.passed);
  // Its gravity-drained top sits where k_rel = r/K_s = 0.1, wetter than Gardner's -2.30 m.
  EXPECT_NEAR(l.psi_top, -0.879, 0.01);
}
