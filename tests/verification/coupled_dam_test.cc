// The earth dam from its FEM state to the flow slide of its upstream shell in one run (fem,
// coupling, sph): seepage and the reservoir's water load in the FEM stage, the mapped soil with
// its pore pressure beside the reservoir as a water body, the liquefied upstream shell as the
// trigger (sph.soil.residual_zone = saturated), and the slide into the reservoir.
#include <gtest/gtest.h>

#include "tests/verification/verify_test_support.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>

#include "coupling/coupling_stage.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "sph/sph_stage.h"

using namespace geohazard;
using namespace geohazard::pipelines;

TEST(CoupledEarthDam, TheLiquefiedUpstreamShellSlidesIntoTheReservoirAndStops) {
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-earth-dam");
  const SceneRun run = run_scene_case(options, "earth-dam.prm", {}, "run");
  ASSERT_EQ(run.status, 0);
  Scene& scene = *run.scene;
  const auto& seeded = scene.coupling_stage()->particles();
  // The FEM mass of the dam (meshes/sites/README.md: shells 1965.25 and 1503 m2 of 2038.7
  // kg/m3, core 950 m2 of 1937.5 kg/m3; straight edges, so exact).
  double mass = 0;
  for (double m : seeded.mass) mass += m;
  const double dam_mass = (1965.25 + 1503.0) * 2038.7 + 950.0 * 1937.5;
  EXPECT_NEAR(mass, dam_mass, 1e-9 * dam_mass);
  // The upstream shell, 1000 times more permeable than the core, holds the reservoir's head:
  // below the reservoir level its pore pressure is hydrostatic to z = 32 m within 2 % of
  // rho_w g 32, and under the water load of its face its effective stress is compressive (the
  // face no longer carries its pore pressure as a tension).
  const double g = 9.81, rho_w = 1000, p32 = rho_w * g * 32;
  double u_error = 0, sv_most_tensile = -1e300;
  std::size_t n_upstream = 0;
  for (std::size_t p = 0; p < seeded.size(); ++p) {
    const double x = seeded.position[2 * p], y = seeded.position[2 * p + 1];
    if (seeded.material[p] != 0 || x > 120 || y > 28) continue;  // upstream_shell, below the level
    ++n_upstream;
    u_error = std::max(u_error, std::abs(seeded.pore_pressure[p] - rho_w * g * (32 - y)) / p32);
    sv_most_tensile = std::max(sv_most_tensile, seeded.stress[6 * p + 1]);
  }
  ASSERT_GT(n_upstream, 50u);
  EXPECT_LT(u_error, 0.02);
  EXPECT_LT(sv_most_tensile, 0.0);

  std::ifstream in(run.output_dir + "/run.json");
  const nlohmann::json record = nlohmann::json::parse(in);
  const auto& rest = record["stages"]["coupling"]["at rest"];
  // The mapped state beside its reservoir, 3 s without the trigger: the median drift is 2.4 %
  // of the local total sigma_v (the largest, 20 %, sits at the core's top under the crest,
  // docs/verification.md), and it barely moves: 4 cm, 1.3e-4 sqrt(g H); the water 2.6e-3.
  EXPECT_LT(rest["median stress drift / |sigma_v| (below 3 dp)"].get<double>(), 0.03);
  EXPECT_LT(rest["largest displacement [m]"].get<double>(), 0.1);
  EXPECT_LT(rest["largest water speed / sqrt(g H)"].get<double>(), 1e-2);

  // The slide: the liquefied fill runs tens of metres into the reservoir (52.9 m past the
  // upstream toe, x = 60 m) and stops (the soil's kinetic energy below 1 % of its peak before
  // the end time); the downstream shell, whose factor of safety is 1.57 at its full strength,
  // stays where it is; nothing leaves the domain.
  const auto& sph_record = record["stages"]["sph"];
  EXPECT_EQ(sph_record["status"].get<std::string>(), "at rest");
  EXPECT_EQ(sph_record["report"]["particles removed"].get<long>(), 0);
  const auto& rows = scene.sph_stage()->summary().rows();
  ASSERT_FALSE(rows.empty());
  const double runout_upstream = rows.back()[11], runout_downstream = rows.back()[10];
  EXPECT_GT(runout_upstream, 20.0);
  EXPECT_LT(runout_upstream, 100.0);
  EXPECT_LT(runout_downstream, 2.0);  // less than one spacing
  ASSERT_EQ(scene.sph_stage()->n_bodies(), 2u);
  std::size_t n_water = 0;
  const auto& water = scene.sph_stage()->particles(1);
  for (std::size_t i = 0; i < water.n_active(); ++i) n_water += water.kind()[i] == sph::Kind::fluid;
  EXPECT_EQ(n_water, 1600u);  // the reservoir: (160 + 240) / 2 x 32 m2 at dp = 2 m

  // Past its stop, the reservoir's waves push the weak shell on, and water caught under the
  // slide's front is pressed against the bed. The walls' pressure alone let it through the
  // bed from t = 31 s, and the run blew up (a water particle 5 m below the bed faster than
  // the sound speed). With the wall guard (sph/wall_guard.h) the sph stage, rerun from the
  // coupling's saved state to 40 s, finishes: no water particle deeper than dp/4 in the bed,
  // nothing lost, and no particle faster than the free fall from the crest, sqrt(2 g 43 m).
  Scene again(options.scenes_dir + "/earth-dam.prm",
              {"sph.end_time=40", "sph.stop_kinetic_fraction=0", "output.visual_interval=10"});
  RunOptions rerun;
  rerun.output_dir = run.output_dir;
  rerun.from = "sph";
  rerun.threads = options.threads;
  rerun.progress = false;
  rerun.plots = false;
  ASSERT_EQ(again.run(rerun), 0);
  std::ifstream in_again(run.output_dir + "/run.json");
  const nlohmann::json longer = nlohmann::json::parse(in_again)["stages"]["sph"];
  EXPECT_EQ(longer["status"].get<std::string>(), "end_time");
  EXPECT_EQ(longer["report"]["particles removed"].get<long>(), 0);
  EXPECT_GT(longer["report"]["particles put back on a wall surface"].get<long>(), 0);
  const auto& reservoir = again.sph_stage()->particles(1);
  double lowest = 1e300;
  for (std::size_t i = 0; i < reservoir.n_active(); ++i)
    if (reservoir.kind()[i] == sph::Kind::fluid)
      lowest = std::min(lowest, reservoir.data(sph::Field::position)[2 * i + 1]);
  EXPECT_GE(lowest, -0.25 * 2.0 * (1 + 1e-9));
  double fastest = 0;
  for (const auto& row : again.sph_stage()->summary().rows()) fastest = std::max(fastest, row[5]);
  EXPECT_LT(fastest, std::sqrt(2 * g * 43));
}
