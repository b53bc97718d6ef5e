// The FEM K0 column carried into SPH in one run (fem, coupling, sph): the mapped stress against
// the closed form, the particle mass against the FEM mass, and the mapped state at rest.
#include <gtest/gtest.h>

#include "tests/verification/verify_test_support.h"

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pipelines/verify/case_runner.h"
#include "pipelines/verify/coupled_column.h"

using namespace geohazard::pipelines;

TEST(CoupledColumn, MappedStateMatchesTheClosedFormAndStaysAtRest) {
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-k0-column");
  const CoupledColumnLevel l = run_coupled_column_level(options, 1);
  // Quadratic elements hold the linear geostatic stress exactly and the least-squares fit per
  // cell reproduces it: the mapped stress is the closed form to round-off (target 1 %).
  EXPECT_LT(l.mapped_error, 1e-8);
  // The particles carry the FEM mass (target 0.5 %), and the mesh has the column's area.
  EXPECT_LT(l.mass_error, 1e-12);
  EXPECT_LT(l.fem_mass_error, 1e-12);
  // Settled in SPH: the stress drifts by the one-layer K0 column's 1.1 % (target 2 %), and the
  // column is at rest.
  EXPECT_LT(l.drift, 0.02);
  EXPECT_GT(l.drift, 0.0);
  EXPECT_LT(l.speed_ratio, 1e-5);
}

TEST(CoupledColumn, TheAtRestCheckReportsTheDriftAndCanStopTheRunout) {
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-k0-column-at-rest");
  auto at_rest = [](const SceneRun& run) {
    std::ifstream in(run.output_dir + "/run.json");
    return nlohmann::json::parse(in)["stages"]["coupling"]["at rest"];
  };
  // The mapped column settles as the SPH K0 column does: about 1.2 % of drift, within 2 %.
  const SceneRun pass = run_scene_case(
      options, "coupled-k0-column.prm",
      {"coupling.at_rest_time=1", "coupling.require_at_rest=true", "sph.end_time=0.01"}, "pass");
  EXPECT_EQ(pass.status, 0);
  const auto record = at_rest(pass);
  EXPECT_TRUE(record["passed"].get<bool>());
  const double drift = record["largest stress drift / |sigma_v| (below 3 dp)"].get<double>();
  EXPECT_GT(drift, 0.005);
  EXPECT_LT(drift, 0.02);
  EXPECT_LT(record["largest speed / sqrt(g H)"].get<double>(), 1e-3);
  EXPECT_TRUE(std::filesystem::exists(pass.output_dir + "/sph/summary.csv"));
  // With a limit below that drift and the check required, the runout does not start: exit 3,
  // the check recorded as failed, no sph/ output.
  const SceneRun fail = run_scene_case(
      options, "coupled-k0-column.prm",
      {"coupling.at_rest_time=1", "coupling.require_at_rest=true", "coupling.at_rest_limit=0.001"},
      "fail");
  EXPECT_EQ(fail.status, 3);
  EXPECT_FALSE(at_rest(fail)["passed"].get<bool>());
  EXPECT_FALSE(std::filesystem::exists(fail.output_dir + "/sph"));
  EXPECT_TRUE(std::filesystem::exists(fail.output_dir + "/coupling/at_rest/sph/summary.csv"));
}
