// Dam break at the coarsest verification level (20 particles across the column width).
//
// The SPH front leads the measured fronts of Martin & Moyce (1952) and Koshizuka & Oka (1996)
// by about 0.2 a at T ~ 1 (see docs/verification.md: the experiments' gate release and bed
// friction slow the early surge; inviscid WCSPH does not have them), so the 5 % target of the
// finest level is not met at any level. What this test pins down at the coarse level:
//  - the front is never behind the experiment by more than 5 %: an inviscid model must lead;
//  - and never ahead of Ritter's (1892) frictionless shallow-water front from a reservoir of
//    depth h0 = 2a, x = a + 2 sqrt(g h0) t, that is Z = 1 + 2T: the column's finite width and
//    its vertical acceleration only slow a real front below it (the computed front, the
//    furthest particle plus dp/2, is allowed that half spacing);
//  - the surge speed dZ/dT over 1.6 <= T <= 3 matches Martin & Moyce within 10 % (Koshizuka &
//    Oka's nine points are too sparse and irregular for a slope: 0.97 then 1.65 past T = 2.7);
//  - the residual column height at the back wall H(tau) matches Martin & Moyce's within 5 % over
//    the run (tau <= 2.4): the draining column, unlike the thin surge tip, is what a
//    free-slip inviscid model must get right (measured 2.6 % at this level).
#include <gtest/gtest.h>

#include <cmath>

#include "pipelines/verify/case_runner.h"
#include "pipelines/verify/dam_break.h"

using namespace geohazard::pipelines;

namespace {
void check_setup(const DamBreakSetup& setup, bool check_speed) {
  VerifyOptions options;
  options.output_dir = testing::TempDir() + "/dam-break";
  options.scenes_dir = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes";
  const DamBreakLevel l = run_dam_break_level(options, setup, 0);
  if (!setup.tau.empty()) {
    EXPECT_LT(l.residual_error, 0.05) << setup.name;
  }
  for (std::size_t k = 0; k < setup.T.size(); ++k) {
    if (setup.T[k] < 1.0 || setup.T[k] > 3.0) continue;
    const double z = interpolate(l.T, l.Z, setup.T[k]);
    EXPECT_GT(z, 0.95 * setup.Z[k]) << setup.name << " at T = " << setup.T[k];
  }
  std::size_t bounded = 0;
  const double half_spacing = 0.5 * l.result.dp / setup.a;
  for (std::size_t k = 0; k < l.T.size(); ++k) {
    if (l.T[k] > 3.0) continue;
    EXPECT_LT(l.Z[k], 1.0 + 2.0 * l.T[k] + half_spacing) << setup.name << " at T = " << l.T[k];
    ++bounded;
  }
  EXPECT_GT(bounded, 10u) << setup.name;
  if (!check_speed) return;
  // Surge speed between the first measured point past T = 1.6 and the last before T = 3.
  std::size_t a = 0, b = 0;
  for (std::size_t k = 0; k < setup.T.size(); ++k) {
    if (setup.T[k] >= 1.6 && a == 0) a = k;
    if (setup.T[k] <= 3.0) b = k;
  }
  const double measured = (setup.Z[b] - setup.Z[a]) / (setup.T[b] - setup.T[a]);
  const double computed = (interpolate(l.T, l.Z, setup.T[b]) - interpolate(l.T, l.Z, setup.T[a])) /
                          (setup.T[b] - setup.T[a]);
  EXPECT_NEAR(computed, measured, 0.10 * measured) << setup.name;
}
}  // namespace

TEST(DamBreak, MartinMoyceCoarseLevel) { check_setup(martin_moyce(), true); }
TEST(DamBreak, KoshizukaOkaCoarseLevel) { check_setup(koshizuka_oka(), false); }
