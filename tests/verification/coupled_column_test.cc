// The FEM K0 column carried into SPH in one run (fem, coupling, sph): the mapped stress against
// the closed form, the particle mass against the FEM mass, and the mapped state at rest.
#include <gtest/gtest.h>

#include "tests/verification/verify_test_support.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "pipelines/verify/case_runner.h"
#include "core/error.h"
#include "pipelines/scene.h"
#include "pipelines/verify/coupled_column.h"
#include "sph/sph_stage.h"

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

TEST(CoupledColumn, AWetColumnCarriesItsPorePressureAndStaysAtRest) {
  // The K0 column with a hydrostatic water table at 6 m (fem.pore_pressure): the FEM state holds
  // the effective stress and u = rho_w g (6 - y). Carried into SPH, the particles hold the
  // total stress sigma' - u I, which balances the full weight, and the law works on the
  // effective one: the column stays as the dry one does. Without the pore pressure the same
  // effective state carries only the buoyant weight and the column settles.
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-k0-column-wet");
  const std::vector<std::string> wet = {"fem.pore_pressure.model=hydrostatic",
                                        "fem.pore_pressure.water_table=6",
                                        "coupling.at_rest_time=1", "sph.end_time=0.01"};
  auto with = [&](std::vector<std::string> more) {
    more.insert(more.begin(), wet.begin(), wet.end());
    return more;
  };
  auto at_rest = [](const SceneRun& run) {
    std::ifstream in(run.output_dir + "/run.json");
    return nlohmann::json::parse(in)["stages"]["coupling"]["at rest"];
  };
  const SceneRun carried = run_scene_case(options, "coupled-k0-column.prm", with({}), "carried");
  ASSERT_EQ(carried.status, 0);
  const auto rest = at_rest(carried);
  // The dry column's 1.1-1.2 % drift (target 2 %), and it barely moves (0.6 mm).
  const double drift = rest["largest stress drift / |sigma_v| (below 3 dp)"].get<double>();
  EXPECT_GT(drift, 0.0);
  EXPECT_LT(drift, 0.02);
  EXPECT_LT(rest["largest displacement [m]"].get<double>(), 2e-3);
  // Each particle carries the closed-form pore pressure of the place it started from, and its
  // total vertical stress is the full weight above it, -rho g (H - y), below the top layers.
  const auto& ps = carried.scene->sph_stage()->particles();
  ASSERT_TRUE(ps.has(geohazard::sph::Field::pore_pressure));
  const double* u = ps.data(geohazard::sph::Field::pore_pressure);
  const double* x0 = ps.data(geohazard::sph::Field::initial_position);
  const double* s = ps.data(geohazard::sph::Field::stress);
  const double rho = 2000, rho_w = 1000, g = 9.81, H = 10, dp = 0.25;
  double u_error = 0, sv_error = 0;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != geohazard::sph::Kind::fluid) continue;
    const double y = x0[2 * i + 1];
    u_error = std::max(u_error, std::abs(u[i] - rho_w * g * std::max(0.0, 6 - y)) / (rho_w * g * 6));
    if (H - y > 3 * dp)
      sv_error = std::max(sv_error, std::abs(s[6 * i + 1] + rho * g * (H - y)) / (rho * g * (H - y)));
  }
  EXPECT_LT(u_error, 1e-9);  // a linear field, mapped exactly and carried unchanged
  EXPECT_LT(sv_error, 0.02);
  // Without it: 43 % drift and 14 mm of settlement in the same second.
  const SceneRun dry = run_scene_case(options, "coupled-k0-column.prm",
                                      with({"sph.soil.pore_pressure=none"}), "dropped");
  ASSERT_EQ(dry.status, 0);
  EXPECT_GT(at_rest(dry)["largest stress drift / |sigma_v| (below 3 dp)"].get<double>(), 0.2);
  EXPECT_GT(at_rest(dry)["largest displacement [m]"].get<double>(), 5e-3);
}

TEST(CoupledColumn, APorePressureRuleThatCannotHoldIsAnInputErrorNamingTheKey) {
  // The time of the rule is checked with the scene; the walls when the SPH stage is built from
  // the mapped file, whose pore pressure decides whether they can take it.
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-k0-column-rules");
  auto message = [&](const std::string& key_value, const std::string& name) {
    try {
      run_scene_case(options, "coupled-k0-column.prm",
                     {"fem.pore_pressure.model=hydrostatic", "fem.pore_pressure.water_table=6",
                      "sph.end_time=0.01", key_value},
                     name);
    } catch (const geohazard::core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string tau = message("sph.soil.pore_pressure=dissipating", "tau");
  EXPECT_NE(tau.find("sph.soil.pore_pressure_time"), std::string::npos) << tau;
  const std::string wall = message("sph.soil.wall_condition=friction", "wall");
  EXPECT_NE(wall.find("sph.soil.wall_condition"), std::string::npos) << wall;
}
