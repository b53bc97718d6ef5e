// Elasto-plastic gravity loading and the strength-reduction search of the FEM stage.
#include <gtest/gtest.h>

#include <algorithm>

#include <cmath>

#include "fem_init/residual_history.h"
#include "fem_init/strength_reduction.h"
#include "fem_test_support.h"
#include "test_support.h"

using namespace geohazard;

namespace {

const auto* mpi_environment =
    testing::AddGlobalTestEnvironment(new testing_support::MpiEnvironment);

std::string scratch(const std::string& name) {
  return testing_support::scratch_dir("fem_plasticity_test", name);
}

constexpr double g = 9.81, pi = 3.14159265358979323846;

/// Laterally confined column of fem-k0-column.prm (H = 10 m, rho = 2000 kg/m^3) of a
/// cohesionless soil with nu = 0.1 and phi = 30 deg. Elastic gravity loading would give
/// sigma'_h = nu/(1 - nu) sigma'_v = 0.11 sigma'_v, beyond the active limit, so every point
/// yields and the stress is the Rankine active state on the compression corner of the yield
/// surface: sigma'_xx = sigma'_zz = Ka sigma'_v with Ka = (1 - sin phi)/(1 + sin phi) = 1/3,
/// sigma'_v = -rho g (H - y) (statically determined). Degree-2 elements hold the linear stress,
/// so only the Newton tolerance (1e-6 of the load) remains: 1e-5 of rho g H.
void expect_active_state(const std::string& model) {
  pipelines::Scene scene(testing_support::scenes_dir() + "/fem-k0-column.prm",
                         {"fem.refinements=1", "fem.plasticity.dp_match=outer",
                          "fem.materials=soil: rho = 2000, E = 1e7, nu = 0.1, model = " + model +
                              ", c = 0, phi = 30, psi = 0"});
  const auto record = scene.fem_stage()->run(scratch(model));
  EXPECT_GT(record["elasto-plastic loading"]["yielding share of quadrature points"].get<double>(),
            0.99);
  const auto q = scene.fem_stage()->quadrature_stresses();
  ASSERT_GT(q.size(), 0u);
  const double H = 10, rho = 2000, scale = rho * g * H;
  const double Ka = (1 - std::sin(pi / 6)) / (1 + std::sin(pi / 6));
  double worst = 0;
  for (std::size_t i = 0; i < q.size(); i += 7) {
    const double sv = -rho * g * (H - q[i + 1]);
    const double exact[4] = {Ka * sv, sv, Ka * sv, 0};
    for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(q[i + 2 + k] - exact[k]) / scale);
  }
  EXPECT_LT(worst, 1e-5) << model;
}

}  // namespace

TEST(FemPlasticity, ConfinedColumnReachesTheRankineActiveStateMohrCoulomb) {
  expect_active_state("mohr_coulomb");
}

// The outer Drucker-Prager cone passes through the Mohr-Coulomb compression corner, which is
// where the active column lies, so it must give the same Ka.
TEST(FemPlasticity, ConfinedColumnReachesTheRankineActiveStateDruckerPragerOuter) {
  expect_active_state("drucker_prager");
}

// With strength to spare the elasto-plastic solve is the elastic one: K0 = nu/(1 - nu).
TEST(FemPlasticity, StrongSoilStaysElastic) {
  pipelines::Scene scene(testing_support::scenes_dir() + "/fem-k0-column.prm",
                         {"fem.materials=soil: rho = 2000, E = 1e7, nu = 0.3, model = "
                          "mohr_coulomb, c = 1e6, phi = 30"});
  const auto record = scene.fem_stage()->run(scratch("strong"));
  EXPECT_EQ(record["elasto-plastic loading"]["yielding share of quadrature points"].get<double>(),
            0.0);
  const auto q = scene.fem_stage()->quadrature_stresses();
  const double K0 = 0.3 / 0.7, scale = 2000 * g * 10;
  for (std::size_t i = 0; i < q.size(); i += 7) {
    const double sv = -2000 * g * (10 - q[i + 1]);
    EXPECT_NEAR(q[i + 3], sv, 1e-6 * scale);
    EXPECT_NEAR(q[i + 2], K0 * sv, 1e-6 * scale);
  }
}

// The search alone, against a criterion with a known threshold: it brackets the threshold
// within the tolerance and reports the middle of the bracket.
TEST(StrengthReduction, BracketsAndBisectsTheThreshold) {
  for (double threshold : {0.3, 1.0 + 1e-9, 1.4321, 3.7}) {
    fem_init::FactorOfSafetySettings s;
    s.tolerance = 0.01;
    s.max_factor = 5;
    const auto fos = fem_init::find_factor_of_safety(s, [&](double f) {
      fem_init::StrengthReductionTrial t;
      t.converged = f < threshold;
      return t;
    });
    EXPECT_TRUE(fos.bracketed) << threshold;
    EXPECT_LT(fos.stable_factor, threshold);
    EXPECT_GE(fos.failed_factor, threshold);
    EXPECT_LE(fos.failed_factor - fos.stable_factor, s.tolerance);
    EXPECT_NEAR(fos.value, threshold, s.tolerance / 2 + 1e-12);
    EXPECT_LE(fos.trials.size(), 12u) << threshold;
  }
}

// A loading that converges into a mechanism has failed. A model slope whose load-displacement
// response softens linearly in F, S_p(F) = 1 - F / F_limit (the stiffness vanishing at the limit
// F_limit = 1.5), and whose Newton iterations converge up to 1.8: the displacement-jump criterion
// finds S_p = min_stiffness_ratio, i.e. F = F_limit (1 - ratio), within the tolerance; with the
// criterion off only non-convergence counts and the search lands at 1.8.
TEST(StrengthReduction, ADisplacementJumpIsAFailure) {
  constexpr double limit = 1.5, diverges = 1.8;
  auto model = [&](double f) {
    fem_init::StrengthReductionTrial t;
    t.converged = f < diverges;
    t.stiffness_ratio = std::max(0.0, 1 - f / limit);
    return t;
  };
  fem_init::FactorOfSafetySettings s;
  s.tolerance = 0.01;
  s.min_stiffness_ratio = 0.01;
  const auto jump = fem_init::find_factor_of_safety(s, model);
  EXPECT_TRUE(jump.bracketed);
  EXPECT_NEAR(jump.value, limit * (1 - s.min_stiffness_ratio), s.tolerance / 2 + 1e-12);
  for (const auto& t : jump.trials)
    EXPECT_EQ(t.stable, t.factor < limit * (1 - s.min_stiffness_ratio)) << t.factor;
  s.min_stiffness_ratio = 0;
  const auto divergence = fem_init::find_factor_of_safety(s, model);
  EXPECT_NEAR(divergence.value, diverges, s.tolerance / 2 + 1e-12);
}

TEST(StrengthReduction, ReportsAnUnbracketedSearch) {
  fem_init::FactorOfSafetySettings s;
  s.max_factor = 3;
  const auto stable = fem_init::find_factor_of_safety(s, [](double) {
    fem_init::StrengthReductionTrial t;
    t.converged = true;
    return t;
  });
  EXPECT_FALSE(stable.bracketed);
  EXPECT_DOUBLE_EQ(stable.stable_factor, 3.0);
  const auto failing = fem_init::find_factor_of_safety(s, [](double) {
    return fem_init::StrengthReductionTrial{};
  });
  EXPECT_FALSE(failing.bracketed);
  EXPECT_DOUBLE_EQ(failing.stable_factor, 0.0);
  EXPECT_NEAR(failing.failed_factor, 0.05, 1e-12);
}

// Newton iterations of a psi = 0 Mohr-Coulomb loading can enter an exact cycle (the ash pond's
// loading: 5.55135e-5, 2.75109e-4, 5.55135e-5, ... of the load). The increment is then given
// up at the first repetition instead of after fem.plasticity.max_iterations; a residual that
// still changes, however slowly, is not a cycle.
TEST(FemPlasticity, AResidualCycleIsRecognisedAtItsFirstRepetition) {
  using fem_init::ResidualHistory;
  for (std::size_t period = 1; period <= ResidualHistory::longest_cycle; ++period) {
    ResidualHistory h;
    const double cycle[4] = {5.55135e-5, 2.75109e-4, 1.2e-4, 3.3e-5};
    for (std::size_t i = 0; i < period; ++i) EXPECT_FALSE(h.repeats(cycle[i])) << period;
    EXPECT_TRUE(h.repeats(cycle[0] * (1 + 0.5 * ResidualHistory::tolerance))) << period;
  }
  ResidualHistory h;  // a period of 5 is beyond what it recognises
  for (double r : {1.0, 2.0, 3.0, 4.0, 5.0}) EXPECT_FALSE(h.repeats(r));
  EXPECT_FALSE(h.repeats(1.0));
  ResidualHistory slow;  // converging by 1e-8 per iteration: not a cycle
  double r = 1e-4;
  for (int i = 0; i < 20; ++i, r *= 1 - 1e-8) EXPECT_FALSE(slow.repeats(r)) << i;
}
