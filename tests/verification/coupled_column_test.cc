// The FEM K0 column carried into SPH in one run (fem, coupling, sph): the mapped stress against
// the closed form, the particle mass against the FEM mass, and the mapped state at rest.
#include <gtest/gtest.h>

#include "tests/verification/verify_test_support.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "pipelines/verify/case_runner.h"
#include "core/error.h"
#include "core/hdf5_file.h"
#include "pipelines/scene.h"
#include "pipelines/verify/coupled_column.h"
#include "sph/sph_stage.h"

using namespace geohazard::pipelines;

namespace {
/// The at-rest record of a run's run.json.
nlohmann::json at_rest(const SceneRun& run) {
  std::ifstream in(run.output_dir + "/run.json");
  return nlohmann::json::parse(in)["stages"]["coupling"]["at rest"];
}

/// The overrides a followed by b.
std::vector<std::string> joined(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}
}  // namespace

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

TEST(CoupledColumn, TheAtRestCheckSettlesForItsWholeTimeWhateverStopsTheRunout) {
  // sph.stop_kinetic_fraction ends a runout once its kinetic energy has fallen below a share of
  // its peak; the at-rest check must not take it, or it ends as soon as the first transient of
  // the mapped column has rung down (at 0.30 s of 1 s here, before the check kept its time).
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-k0-column-at-rest-time");
  const SceneRun run = run_scene_case(
      options, "coupled-k0-column.prm",
      {"coupling.at_rest_time=1", "sph.stop_kinetic_fraction=0.01", "sph.end_time=0.01"}, "time");
  ASSERT_EQ(run.status, 0);
  std::ifstream summary(run.output_dir + "/coupling/at_rest/sph/summary.csv");
  std::string line, last;
  while (std::getline(summary, line))
    if (!line.empty() && line[0] != '#') last = line;
  EXPECT_NEAR(std::stod(last.substr(0, last.find(','))), 1.0, 1e-6) << last;
  EXPECT_DOUBLE_EQ(at_rest(run)["settling time [s]"].get<double>(), 1.0);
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
  auto with = [&](const std::vector<std::string>& more) { return joined(wet, more); };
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

TEST(CoupledColumn, ASubmergedColumnUnderAWaterBodyStaysAtRest) {
  // The column under 4 m of free water (a reservoir over level ground): the FEM state with the
  // water table and the free water level at 14 m and the water's load on the top
  // (fem.water_loads), the soil body from the mapped particles with its pore pressure, and the
  // free water as a second body (sph.modules = soil, water) from a box over the column. The
  // water:soil interaction carries the water's weight onto the soil, so the state stays.
  const VerifyOptions options =
      geohazard::testing_support::verify_options("coupled-k0-column-submerged");
  const std::vector<std::string> submerged = {
      "fem.pore_pressure.model=hydrostatic", "fem.pore_pressure.water_table=14",
      "fem.water_loads=top: level 14",       "geometry.tank=0,0,1,15",
      "coupling.at_rest_time=1",             "sph.end_time=0.01"};
  auto with = [&](const std::vector<std::string>& more) { return joined(submerged, more); };
  const SceneRun water = run_scene_case(
      options, "coupled-k0-column.prm",
      with({"sph.modules=soil, water", "geometry.fluid=0,10,1,14", "geometry.fluid_materials=water"}),
      "water");
  ASSERT_EQ(water.status, 0);
  ASSERT_EQ(water.scene->sph_stage()->n_bodies(), 2u);
  const auto rest = at_rest(water);
  // Measured: 1.08 % of the local total sigma_v (target 2 %; the water:soil interface's error
  // of about 2 % of the water load, as in the water-on-soil case), 7.1 % of the buoyant
  // effective sigma'_v, 0.9 mm of settlement, the water at 5e-4 sqrt(g H).
  const double drift = rest["largest stress drift / |sigma_v| (below 3 dp)"].get<double>();
  EXPECT_GT(drift, 0.0);
  EXPECT_LT(drift, 0.02);
  EXPECT_GT(rest["largest effective stress drift / |sigma'_v| (below 3 dp)"].get<double>(), drift);
  EXPECT_LT(rest["largest displacement [m]"].get<double>(), 2e-3);
  EXPECT_GT(rest["largest water speed / sqrt(g H)"].get<double>(), 0.0);
  EXPECT_LT(rest["largest water speed / sqrt(g H)"].get<double>(), 1e-2);
  // Without the water body the same state has nothing to hold its surface down: 71 % drift
  // and 29 mm of heave in the same second.
  const SceneRun bare = run_scene_case(options, "coupled-k0-column.prm", with({}), "no-water");
  ASSERT_EQ(bare.status, 0);
  EXPECT_GT(at_rest(bare)["largest stress drift / |sigma_v| (below 3 dp)"].get<double>(), 0.2);
  EXPECT_GT(at_rest(bare)["largest displacement [m]"].get<double>(), 1e-2);
}

TEST(CoupledColumn, TheSaturatedZoneStartsAtItsResidualStrength) {
  // The wet column (water table at 6 m) of a Mohr-Coulomb soil (phi' = 35 deg, linear softening
  // to 10 deg): sph.soil.residual_zone = saturated starts the particles below the water table
  // (u > 0 in the particle file) fully softened, those above keep their peak strength. The
  // mapped FEM plastic strain is in the file (zero: the K0 state lies inside the peak cone).
  const VerifyOptions options =
      geohazard::testing_support::verify_options("coupled-k0-column-residual");
  const SceneRun run = run_scene_case(
      options, "coupled-k0-column.prm",
      {"fem.pore_pressure.model=hydrostatic", "fem.pore_pressure.water_table=6",
       "fem.materials=soil: rho = 2000, E = 1e7, nu = 0.3, model = mohr_coulomb, c = 0, phi = 35",
       "sph.soil.model=mohr_coulomb", "sph.soil.friction_angle=35",
       "sph.soil.softening=linear", "sph.soil.residual_friction_angle=10",
       "sph.soil.softening_strain=0.05", "sph.soil.residual_zone=saturated", "sph.max_steps=1"},
      "saturated");
  ASSERT_EQ(run.status, 0);
  const auto& ps = run.scene->sph_stage()->particles();
  const double* eps = ps.data(geohazard::sph::Field::plastic_strain);
  const double* x0 = ps.data(geohazard::sph::Field::initial_position);
  std::size_t below = 0, above = 0;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != geohazard::sph::Kind::fluid) continue;
    if (x0[2 * i + 1] < 6) {
      ++below;
      EXPECT_GE(eps[i], 0.05) << "y = " << x0[2 * i + 1];
    } else {
      ++above;
      EXPECT_LT(eps[i], 1e-12) << "y = " << x0[2 * i + 1];
    }
  }
  EXPECT_EQ(below, 4u * 24u);  // 6 m of the 1 m column at dp = 0.25 m
  EXPECT_EQ(above, 4u * 16u);
  const geohazard::core::Hdf5Reader file(run.output_dir + "/coupling/particles_t0.h5");
  ASSERT_TRUE(file.has("plastic_strain"));
  for (double e : file.read_real("plastic_strain")) EXPECT_EQ(e, 0.0);
}

TEST(CoupledColumn, TheSoilBodyTakesTheMappedParticlesAndComesFirst) {
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-k0-column-order");
  try {
    run_scene_case(options, "coupled-k0-column.prm",
                   {"sph.modules=water, soil", "geometry.tank=0,0,1,15", "geometry.fluid=0,10,1,14",
                    "geometry.fluid_materials=water", "sph.end_time=0.01"},
                   "order");
    ADD_FAILURE() << "no error";
  } catch (const geohazard::core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sph.modules = soil"), std::string::npos) << e.what();
  }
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

TEST(CoupledColumn, ASeepageTriggerRaisesThePorePressureAndKeepsTheTotalStress) {
  // The K0 column with steady seepage from a head of 6 m at its base (no flow elsewhere: a
  // uniform head, u = rho_w g (6 - y) below 6 m) and a trigger that raises it to 8 m
  // (fem.seepage.trigger_boundaries): the at-rest check runs the initial state, the runout
  // starts with u = rho_w g (8 - y) and the same total stress, so sigma' falls by the rise.
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-k0-column-trigger");
  const std::vector<std::string> wet = {
      "fem.materials=soil: rho = 2000, E = 1e7, nu = 0.3, k_h = 1e-5, k_v = 1e-5, g_a = 2, "
      "g_n = 2",
      "fem.pore_pressure.model=seepage", "fem.seepage.boundaries=base: head 6",
      "fem.seepage.trigger_boundaries=base: head 8", "coupling.at_rest_time=1",
      "sph.end_time=0.01"};
  const SceneRun run = run_scene_case(options, "coupled-k0-column.prm", wet, "trigger");
  ASSERT_EQ(run.status, 0);
  const double rho = 2000, rho_w = 1000, g = 9.81, H = 10, dp = 0.25;
  // The FEM stage: the largest rise is the 2 m of head below the first water table (above it
  // the suction S u of the first state is smaller than u), to the seepage tolerance.
  std::ifstream in(run.output_dir + "/run.json");
  const auto record = nlohmann::json::parse(in)["stages"]["fem"]["seepage trigger"];
  EXPECT_NEAR(record["largest rise of the pore pressure [Pa]"].get<double>(), rho_w * g * 2,
              1e-6 * rho_w * g * 2);
  // ParaView shows the trigger's head and pore pressure beside the first state's.
  std::ifstream pvtu_file(run.output_dir + "/fem/fem_0000.pvtu");
  const std::string pvtu((std::istreambuf_iterator<char>(pvtu_file)), std::istreambuf_iterator<char>());
  EXPECT_NE(pvtu.find("trigger_pore_pressure [Pa]"), std::string::npos);
  EXPECT_NE(pvtu.find("trigger_total_head [m]"), std::string::npos);
  // The runout: u of the trigger (a linear field, mapped exactly), and the total vertical stress
  // still the full weight above each particle (within the 2 % of the wet column).
  const auto& ps = run.scene->sph_stage()->particles();
  const double* u = ps.data(geohazard::sph::Field::pore_pressure);
  const double* x0 = ps.data(geohazard::sph::Field::initial_position);
  const double* s = ps.data(geohazard::sph::Field::stress);
  double u_error = 0, sv_error = 0;
  std::size_t below = 0;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != geohazard::sph::Kind::fluid) continue;
    const double y = x0[2 * i + 1];
    if (y < 8) {
      ++below;
      u_error = std::max(u_error, std::abs(u[i] - rho_w * g * (8 - y)) / (rho_w * g * 8));
    }
    if (H - y > 3 * dp)
      sv_error = std::max(sv_error, std::abs(s[6 * i + 1] + rho * g * (H - y)) / (rho * g * (H - y)));
  }
  EXPECT_EQ(below, 4u * 32u);
  EXPECT_LT(u_error, 1e-6);
  EXPECT_LT(sv_error, 0.02);
  // Both pore pressures are in the particle file; with the trigger turned off the runout starts
  // with the first one.
  const geohazard::core::Hdf5Reader file(run.output_dir + "/coupling/particles_t0.h5");
  EXPECT_TRUE(file.has("pore_pressure"));
  EXPECT_TRUE(file.has("pore_pressure_trigger"));
  const SceneRun off = run_scene_case(options, "coupled-k0-column.prm",
                                      joined(wet, {"sph.soil.pore_pressure_trigger=false"}), "off");
  ASSERT_EQ(off.status, 0);
  // The at-rest check ran the state before the trigger in both: the same drift to the last
  // digit (2.7 %: the suction above the water table, which the hydrostatic column lacks).
  const double drift = at_rest(run)["largest stress drift / |sigma_v| (below 3 dp)"].get<double>();
  EXPECT_GT(drift, 0.0);
  EXPECT_EQ(drift, at_rest(off)["largest stress drift / |sigma_v| (below 3 dp)"].get<double>());
  const auto& po = off.scene->sph_stage()->particles();
  const double* uo = po.data(geohazard::sph::Field::pore_pressure);
  const double* xo = po.data(geohazard::sph::Field::initial_position);
  for (std::size_t i = 0; i < po.n_active(); ++i) {
    if (po.kind()[i] == geohazard::sph::Kind::fluid && xo[2 * i + 1] < 6) {
      EXPECT_NEAR(uo[i], rho_w * g * (6 - xo[2 * i + 1]), 1e-6 * rho_w * g * 6);
    }
  }
}

TEST(CoupledColumn, ASeepageTriggerWithoutItsSeepageOrOnAnUnknownCurveIsAnInputError) {
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-k0-column-trigger-bad");
  auto message = [&](const std::vector<std::string>& keys, const std::string& name) {
    try {
      run_scene_case(options, "coupled-k0-column.prm", keys, name);
    } catch (const geohazard::core::InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string dry = message({"fem.seepage.trigger_boundaries=base: head 8"}, "dry");
  EXPECT_NE(dry.find("fem.seepage.trigger_boundaries"), std::string::npos) << dry;
  EXPECT_NE(dry.find("fem.pore_pressure.model = seepage"), std::string::npos) << dry;
  const std::string unknown = message(
      {"fem.materials=soil: rho = 2000, E = 1e7, nu = 0.3, k_h = 1e-5, k_v = 1e-5, g_a = 2, g_n = 2",
       "fem.pore_pressure.model=seepage", "fem.seepage.boundaries=base: head 6",
       "fem.seepage.trigger_boundaries=crest: head 8"},
      "unknown");
  EXPECT_NE(unknown.find("fem.seepage.trigger_boundaries"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("crest"), std::string::npos) << unknown;
}
