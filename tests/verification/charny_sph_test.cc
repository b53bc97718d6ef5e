// Steady seepage through the rectangular dam in the two-phase SPH soil at the coarsest
// verification level (dp = 0.5 m): Charny's discharge and the FEM stage's phreatic surface,
// isotropic and with k_v = k_h / 4.
#include "pipelines/verify/charny_sph.h"

#include <gtest/gtest.h>

#include <cmath>

#include "verify_test_support.h"

using namespace geohazard::pipelines;

TEST(CharnySph, TheDamsDischargeIsCharnysAndItsPhreaticSurfaceTheFemStages) {
  // The targets: q within 2 % of K (h1^2 - h2^2) / (2 L) = 4.8 m2/s (measured 0.28 %),
  // and here the phreatic surface within 2 % of h1 of the FEM stage's (measured 0.64 %), at a
  // steady state (inflow and outflow within 1 % of q; measured 0.012 %).
  const auto options = geohazard::testing_support::verify_options("charny-sph");
  const CharnyFem fem = charny_fem(options, 1.0);
  ASSERT_GT(fem.line.size(), 20u);
  const CharnySphLevel l = run_charny_sph_level(options, 0, 1.0, fem);
  EXPECT_NEAR(l.q_charny, 4.8, 1e-12);
  EXPECT_LT(l.result.error, 0.02);
  EXPECT_LT(l.line_difference, 0.02);
  EXPECT_LT(l.imbalance, 1e-2);
  EXPECT_TRUE(l.result.passed);
  // Part of the water leaves through the seepage face above the tailwater (the FEM stage's
  // share is 0.34-0.40 with the mesh).
  EXPECT_GT(l.face_share, 0.2);
  EXPECT_LT(l.face_share, 0.6);
  EXPECT_GT(l.exit_height, 2.5);
}

TEST(CharnySph, AnAnisotropicDamCarriesItsLowVerticalConductivity) {
  // k_v = k_h / 4: Charny's q = k_h (h1^2 - h2^2) / (2 L) still holds (measured 0.33 %), but
  // the phreatic surface stands higher and more of q leaves through the seepage face. The
  // FEM stage's lines with and without the anisotropy lie up to 23 % of h1 apart; the SPH
  // line follows the anisotropic one (measured 0.54 % of h1 rms at dp = 0.5 m; its largest
  // difference, 2.0 %, is at the exit column, where the line bends onto the face, and falls to
  // 1.46 % at dp = 0.25 m: the 2 % target on it is for the finest level, docs/verification.md).
  const auto options = geohazard::testing_support::verify_options("charny-sph-kv");
  const CharnyFem isotropic = charny_fem(options, 1.0);
  const CharnyFem fem = charny_fem(options, 0.25);
  const CharnySphLevel l = run_charny_sph_level(options, 0, 0.25, fem);
  EXPECT_LT(l.result.error, 0.02);
  EXPECT_LT(l.imbalance, 1e-2);
  EXPECT_LT(l.line_rms, 0.01);
  EXPECT_LT(l.line_difference, 0.03);
  // The same particles against the isotropic FEM line: far off.
  EXPECT_GT(phreatic_difference(l.surface, isotropic.line)[1], 0.05);
  // The seepage face's share: the FEM's 0.57 (0.40 isotropic), measured 0.53.
  EXPECT_NEAR(l.face_share, fem.face_share, 0.06);
  EXPECT_GT(l.face_share, isotropic.face_share + 0.08);
}
