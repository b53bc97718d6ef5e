// Steady seepage through the rectangular dam in the two-phase SPH soil at the coarsest
// verification level (dp = 0.5 m): Charny's discharge and the FEM stage's phreatic surface,
// isotropic and with k_v = k_h / 4.
#include "pipelines/verify/charny_sph.h"

#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "verify_test_support.h"

using namespace geohazard::pipelines;

TEST(CharnySph, TheDamsDischargeIsCharnysAndItsPhreaticSurfaceTheFemStages) {
  // The targets: q within 2 % of K (h1^2 - h2^2) / (2 L) = 4.8 m2/s (measured 0.15 %),
  // and here the phreatic surface within 2 % of h1 of the FEM stage's (measured 0.44 %), at a
  // steady state (inflow and outflow within 1 % of q; measured 0.009 %).
  const auto options = geohazard::testing_support::verify_options("charny-sph");
  const CharnyFem fem = charny_fem(options, 1.0);
  ASSERT_GT(fem.line.size(), 20u);
  const CharnySphLevel l = run_charny_sph_level(options, 0, 1.0, fem);
  EXPECT_NEAR(l.q_charny, 4.8, 1e-12);
  EXPECT_LT(l.result.error, 0.02);
  EXPECT_LT(l.line_difference, 0.02);
  EXPECT_LT(l.imbalance, 1e-2);
  EXPECT_TRUE(l.result.passed);
  // Part of the water leaves through the seepage face above the tailwater: the FEM stage's
  // share is 0.40; measured 0.38. (With wall particles past the toe line's end, before they
  // were left out, it was 0.30.)
  EXPECT_NEAR(l.face_share, fem.face_share, 0.04);
  EXPECT_GT(l.exit_height, 2.5);
}

TEST(CharnySph, AnAnisotropicDamCarriesItsLowVerticalConductivity) {
  // k_v = k_h / 4: Charny's q = k_h (h1^2 - h2^2) / (2 L) still holds (measured 0.12 %), but
  // the phreatic surface stands higher and more of q leaves through the seepage face. The
  // FEM stage's lines with and without the anisotropy lie up to 23 % of h1 apart; the SPH
  // line follows the anisotropic one (measured 0.53 % of h1 rms at dp = 0.5 m; its largest
  // difference, 1.98 %, is at the exit column, where the line bends onto the face, and falls to
  // 1.45 % at dp = 0.25 m: the 2 % target on it is for the finest level, docs/verification.md).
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
  // The seepage face's share: the FEM's 0.57 (0.40 isotropic), measured 0.565 (0.53 with wall
  // particles past the toe line's end).
  EXPECT_NEAR(l.face_share, fem.face_share, 0.025);
  EXPECT_GT(l.face_share, isotropic.face_share + 0.08);
}

TEST(CharnySph, ASoilStandingOffAWallByAGapKeepsItsWaterAtRest) {
  // The dam closed by walls on both sides, its water table at the reservoir's level 10 m: a
  // hydrostatic state, no flow. The upstream wall stands 0.02 m (0.04 dp) off the soil, as
  // where a skeleton has moved away from a wall under the seepage force. The soil beside the
  // gap is no free surface: no water may leave through it, whether the wall is drained at the
  // reservoir's head or impermeable. (Before the free-surface share took the ghosts at the
  // soil's own spacing, the first row drained at u = 0 through the gap: 3.8 m2/s with the wall
  // drained, 2.9 m2/s with it closed, against Charny's 4.8 m2/s for the whole dam.)
  const auto options = geohazard::testing_support::verify_options("charny-sph-gap");
  const std::string scene = options.scenes_dir + "/charny-dam-sph.prm";
  for (const bool drained : {true, false}) {
    const CaseRun run = run_case(
        options, scene,
        {"sph.end_time=0.2", "geometry.wall_lines=-0.02, 12, -0.02, 0, 10, 0, 10, 12",
         "sph.soil.water_table=10",
         std::string("sph.soil.drained_walls=") + (drained ? "-2, -2, 0.001, 10: head 10" : "")},
        std::string("gap-") + (drained ? "drained" : "closed"));
    const nlohmann::json report = run.scene->sph_stage()->module(0).report();
    const double q_face = report.at("discharge through the drained surface at the end [m2/s]");
    EXPECT_LT(std::abs(q_face), 5e-3) << drained;  // 0.1 % of Charny's q; measured 0
    if (drained) {
      const double q_wall = report.at("drained_walls (water out < 0: in)")
                                .at(0)
                                .at("discharge at the end [m2/s]")
                                .get<double>();
      EXPECT_LT(std::abs(q_wall), 5e-3);  // measured 6.9e-4
    }
  }
}
