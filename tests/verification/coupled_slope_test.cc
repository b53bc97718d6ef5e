// Griffiths & Lane's slope carried from its FEM state into SPH: with its own strength it stands,
// with the strength divided by 1.3 times its factor of safety it fails and runs out; a stiff
// and a soft version of it map and run, and the soft one's settlement is reported.
#include <gtest/gtest.h>

#include "tests/verification/verify_test_support.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "coupling/coupling_stage.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "pipelines/verify/coupled_slope.h"
#include "sph/sph_stage.h"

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

namespace {
std::string slope_material(const std::string& E) {
  return "fem.materials=soil: rho = 2038.7359836901, E = " + E +
         ", nu = 0.3, model = mohr_coulomb, c = 10e3, phi = 20, psi = 0";
}
nlohmann::json run_record(const SceneRun& run) {
  std::ifstream in(run.output_dir + "/run.json");
  return nlohmann::json::parse(in);
}
double largest_stress_difference(const SceneRun& a, const SceneRun& b) {
  const auto& pa = a.scene->coupling_stage()->particles();
  const auto& pb = b.scene->coupling_stage()->particles();
  EXPECT_EQ(pa.size(), pb.size());
  double worst = 0;
  for (std::size_t k = 0; k < std::min(pa.stress.size(), pb.stress.size()); ++k)
    worst = std::max(worst, std::abs(pa.stress[k] - pb.stress[k]));
  return worst;
}
}  // namespace

TEST(CoupledSlope, AStiffAndASoftSlopeMapAndRunAndTheSoftOneIsReported) {
  // The slope with E = 1e9 Pa (ten times the scene's) and 1e5 Pa (a thousandth). A small-strain
  // elasto-plastic gravity loading of a body of one E scales its displacement by 1/E and keeps
  // its stress, so the stiff state is the scene's with a tenth of the displacement; the soft one
  // would settle by 76 % of the slope's height, far beyond small strain, and the stages say so.
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-slope-extremes");
  const double rho = 2038.7359836901, g = 9.81, H = 10, scale = rho * g * H;
  const SceneRun reference =
      run_scene_case(options, "coupled-slope.prm", {"sph.end_time=0.01"}, "reference");
  ASSERT_EQ(reference.status, 0);
  // Stiff: at rest for 0.5 s (40 P-wave transits; C_d near-critical for its first mode), then
  // the runout of the scene's trigger for 1 s.
  const SceneRun stiff = run_scene_case(
      options, "coupled-slope.prm",
      {slope_material("1e9"), "coupling.at_rest_time=0.5", "coupling.at_rest_damping=137",
       "sph.end_time=1"},
      "stiff");
  ASSERT_EQ(stiff.status, 0);
  const auto fem_reference = run_record(reference)["stages"]["fem"];
  const auto stiff_record = run_record(stiff);
  const auto& fem_stiff = stiff_record["stages"]["fem"];
  // The stress the same to the Newton tolerance (measured 1.3e-7 of rho g H), the displacement
  // a tenth (to 1e-6).
  EXPECT_LT(largest_stress_difference(stiff, reference), 1e-5 * scale);
  EXPECT_NEAR(fem_stiff["max nodal displacement [m]"].get<double>(),
              0.1 * fem_reference["max nodal displacement [m]"].get<double>(),
              1e-6 * fem_reference["max nodal displacement [m]"].get<double>());
  const auto& stiff_rest = stiff_record["stages"]["coupling"]["at rest"];
  EXPECT_LT(stiff_rest["median stress drift / |sigma_v| (below 3 dp)"].get<double>(), 0.02);
  EXPECT_LT(stiff_rest["largest displacement [m]"].get<double>(), 1e-3);
  EXPECT_EQ(stiff_record["stages"]["sph"]["report"]["particles removed"].get<long>(), 0);

  // Soft: the FEM stage warns that its displacement (7.6 m) is beyond small strain; the
  // stress still matches, apart from the load path (its loading takes one halved increment
  // fewer: 5.8e-3 of rho g H). The mapped state then does not stay at rest (6 s, 5 P-wave
  // transits): the check fails and reports metres of settlement, and the run goes on to the
  // runout; with coupling.require_at_rest the runout does not start (exit 3).
  const std::vector<std::string> soft_keys = {slope_material("1e5"), "coupling.at_rest_time=6",
                                              "coupling.at_rest_damping=1.4", "sph.end_time=1"};
  const SceneRun soft = run_scene_case(options, "coupled-slope.prm", soft_keys, "soft");
  ASSERT_EQ(soft.status, 0);
  const auto soft_record = run_record(soft);
  EXPECT_LT(largest_stress_difference(soft, reference), 1e-2 * scale);
  EXPECT_GT(soft_record["stages"]["fem"]["max nodal displacement / mesh height"].get<double>(),
            0.5);
  bool warned = false;
  for (const auto& w : soft_record["warnings"])
    warned = warned || w.get<std::string>().find("beyond small strain") != std::string::npos;
  EXPECT_TRUE(warned);
  const auto& soft_rest = soft_record["stages"]["coupling"]["at rest"];
  EXPECT_FALSE(soft_rest["passed"].get<bool>());
  EXPECT_GT(soft_rest["largest displacement [m]"].get<double>(), 1.0);
  EXPECT_EQ(soft_record["stages"]["sph"]["report"]["particles removed"].get<long>(), 0);
  std::vector<std::string> required = soft_keys;
  required.push_back("coupling.require_at_rest=true");
  const SceneRun stopped = run_scene_case(options, "coupled-slope.prm", required, "soft-required");
  EXPECT_EQ(stopped.status, 3);
}

TEST(CoupledCut, ANearVerticalFaceStandsWithItsStrengthAndCollapsesBelowIt) {
  // The 6 m cut at 84 deg (near-vertical-cut.prm, meshed from its survey profile; FoS 1.379).
  // With its strength it stands: the at-rest check moves it by about 1 cm (bound: 1 % of H) and
  // the runout of 2 s with strength factor 1 leaves the toe by less than a spacing. With the
  // strength divided by 1.3 x 1.379 the face collapses, runs out past the toe by a distance of
  // the order of H (3.3 m), and comes to rest; nothing leaves the domain.
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-cut");
  const double H = 6, dp = 0.25;
  const SceneRun standing = run_scene_case(
      options, "near-vertical-cut.prm", {"sph.soil.strength_factor=1", "sph.end_time=2"}, "standing");
  ASSERT_EQ(standing.status, 0);
  const auto stand_record = run_record(standing);
  EXPECT_LT(stand_record["stages"]["coupling"]["at rest"]["largest displacement [m]"].get<double>(),
            0.01 * H);
  const auto& stand_rows = standing.scene->sph_stage()->summary().rows();
  ASSERT_FALSE(stand_rows.empty());
  EXPECT_LT(stand_rows.back()[10], dp);
  const SceneRun failing = run_scene_case(options, "near-vertical-cut.prm", {}, "failing");
  ASSERT_EQ(failing.status, 0);
  const auto fail_record = run_record(failing);
  EXPECT_EQ(fail_record["stages"]["sph"]["status"].get<std::string>(), "at rest");
  EXPECT_EQ(fail_record["stages"]["sph"]["report"]["particles removed"].get<long>(), 0);
  const auto& rows = failing.scene->sph_stage()->summary().rows();
  ASSERT_FALSE(rows.empty());
  EXPECT_GT(rows.back()[10], 0.1 * H);
  EXPECT_LT(rows.back()[10], 2.0 * H);
}
