// The MSW dumpsite from its FEM state to its runout in one run (fem, coupling, sph): the waste
// carries the FEM mass, stays above the ground the foundation gives it, and with its strength
// halved runs out past both toes.
#include <gtest/gtest.h>

#include "tests/verification/verify_test_support.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "coupling/coupling_stage.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "sph/sph_stage.h"

using namespace geohazard;
using namespace geohazard::pipelines;

TEST(CoupledDumpsite, TheWasteKeepsItsMassStaysOnTheGroundAndRunsOutPastBothToes) {
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-dumpsite");
  // The stages without the strength reduction and the at-rest check, and the strength halved
  // as the trigger: 20 s of the runout.
  const SceneRun run = run_scene_case(options, "dumpsite.prm",
                                      {"sph.end_time=20", "sph.stop_kinetic_fraction=0",
                                       "fem.factor_of_safety.enabled=false",
                                       "coupling.trigger_fos_multiple=0", "coupling.at_rest_time=0",
                                       "sph.soil.strength_factor=2", "fem.mesh_size_factor=1"},
                                      "run");
  ASSERT_EQ(run.status, 0);
  Scene& scene = *run.scene;
  const auto& seeded = scene.coupling_stage()->particles();
  // The waste's FEM mass: its area (9875 m2, meshes/sites/README.md) times 1223.2 kg/m3, to the
  // accuracy of the mesh's straight edges (the outline is polygonal: exact).
  double mass = 0;
  for (double m : seeded.mass) mass += m;
  EXPECT_NEAR(mass, 9875.0 * 1223.2, 1e-9 * mass);
  const auto& ps = scene.sph_stage()->particles();
  const double* x = ps.data(sph::Field::position);
  double west = 1e300, east = -1e300, lowest = 1e300;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    ++n;
    west = std::min(west, x[2 * i]);
    east = std::max(east, x[2 * i]);
    // The foundation's surface under the waste and its flanks is z = 0 for x < 331 m and
    // falls to -1 m at 340 m and -1.67 m at 365 m (msw_dumpsite.csv): no particle goes below it
    // by more than half a spacing.
    const double ground = x[2 * i] < 331.1 ? 0.0 : -1.0 - 0.67 * std::clamp((x[2 * i] - 340) / 25, 0.0, 1.0);
    lowest = std::min(lowest, x[2 * i + 1] - ground);
  }
  EXPECT_EQ(n, seeded.size()) << "no particle may leave the domain";
  EXPECT_GT(lowest, -1.0) << "a particle sank through the ground";
  // Toes at x = 50 m (west) and 365 m (east); with phi' reduced to 14.9 deg both flanks
  // (26.6 and 21.8 deg) fail and run out by tens of metres (35 and 30 m after 40 s).
  EXPECT_LT(west, 50.0 - 10.0);
  EXPECT_GT(east, 365.0 + 10.0);
}

TEST(Dumpsite, TheDefaultRunTakesTheSiteFromItsFemStateToRestInOneRun) {
  // The README's default run as it stands: gravity loading and the factor of safety, the
  // mapping, the at-rest check, the trigger F = 1.2 FoS and the runout until it stops.
  const VerifyOptions options = geohazard::testing_support::verify_options("dumpsite");
  const SceneRun run = run_scene_case(options, "dumpsite.prm", {}, "run");
  ASSERT_EQ(run.status, 0);
  std::ifstream in(run.output_dir + "/run.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  const auto& fos = manifest["stages"]["fem"]["strength reduction"];
  ASSERT_TRUE(fos["bracketed"].get<bool>());
  // The mound has stood for decades (FoS > 1); its 1V:2H flank without cohesion would have
  // tan 28 / tan 26.6 = 1.06, and c' = 10 kPa over 25-50 m of waste adds a few tenths.
  const double F = fos["factor of safety"].get<double>();
  EXPECT_GT(F, 1.06);
  EXPECT_LT(F, 2.0);
  const auto& coupling = manifest["stages"]["coupling"];
  EXPECT_NEAR(coupling["trigger"]["sph.soil.strength_factor"].get<double>(), 1.2 * F, 1e-12 * F);
  EXPECT_LT(coupling["at rest"]["median stress drift / |sigma_v| (below 3 dp)"].get<double>(), 0.02);
  EXPECT_EQ(manifest["stages"]["sph"]["status"].get<std::string>(), "at rest");
  // The waste keeps its mass and runs out past both toes (x = 50 and 365 m).
  Scene& scene = *run.scene;
  const auto& ps = scene.sph_stage()->particles();
  const double* x = ps.data(sph::Field::position);
  double west = 1e300, east = -1e300, mass = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    ++n;
    mass += ps.data(sph::Field::mass)[i];
    west = std::min(west, x[2 * i]);
    east = std::max(east, x[2 * i]);
  }
  EXPECT_EQ(n, scene.coupling_stage()->particles().size());
  EXPECT_NEAR(mass, 9875.0 * 1223.2, 1e-9 * mass);
  EXPECT_LT(west, 50.0 - 10.0);
  EXPECT_GT(east, 365.0 + 10.0);
}

TEST(SurveyDumpsite, TheFemStageMeshesTheSurveyProfileAndTheWasteKeepsItsArea) {
  // survey-dumpsite.prm starts from the profile CSV: the fem stage meshes it under fem/, and the
  // coupling seeds the waste with the mass of the area the profile encloses (meshes/sites/
  // README.md: waste 9875 m2, foundation 6225 m2). Up to the mapping only, without the
  // strength reduction: the runout is dumpsite.prm's.
  const VerifyOptions options = geohazard::testing_support::verify_options("survey-dumpsite");
  const SceneRun run = run_scene_case(options, "survey-dumpsite.prm",
                                      {"scene.stages=fem, coupling",
                                       "fem.factor_of_safety.enabled=false",
                                       "coupling.trigger_fos_multiple=0", "coupling.at_rest_time=0"},
                                      "run");
  ASSERT_EQ(run.status, 0);
  std::ifstream in(run.output_dir + "/run.json");
  const nlohmann::json manifest = nlohmann::json::parse(in);
  const auto& fem = manifest["stages"]["fem"];
  EXPECT_NEAR(fem["area [m^2]"].get<double>(), 9875.0 + 6225.0, 1e-9 * 16100.0);
  // The CSV's 5 m cells times fem.mesh_size_factor = 2.
  EXPECT_NEAR(fem["mesh from the survey profile"]["mesh size [m]"].get<double>(), 10.0, 1e-12);
  EXPECT_TRUE(std::filesystem::is_regular_file(run.output_dir + "/fem/msw_dumpsite.geo"));
  EXPECT_TRUE(std::filesystem::is_regular_file(run.output_dir + "/fem/msw_dumpsite.msh"));
  double mass = 0;
  for (double m : run.scene->coupling_stage()->particles().mass) mass += m;
  EXPECT_NEAR(mass, 9875.0 * 1223.2, 1e-9 * mass);
}
