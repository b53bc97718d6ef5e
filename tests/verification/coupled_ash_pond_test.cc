// The coal-ash pond from its FEM state to the failure of its raises on the liquefied ash in one
// run (fem, coupling, sph): seepage from the pond through the ash and the drained dykes,
// elasto-plastic gravity loading, the trigger's second seepage (the pond raised by 1 m), the
// mapped ash and dykes with their pore pressure, the saturated ash at its residual strength,
// and the slump over the ground downstream with the pore water undrained. The factor of safety
// (1.445) is left out here: its strength reduction takes minutes (docs/verification.md, "the
// coal-ash pond").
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

TEST(CoupledAshPond, TheRaisesFailOnTheLiquefiedAshAndComeToRestWithoutGainingEnergy) {
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-ash-pond");
  const SceneRun run = run_scene_case(
      options, "ash-pond.prm", {"fem.factor_of_safety.enabled=false", "sph.end_time=60"}, "run");
  ASSERT_EQ(run.status, 0);
  Scene& scene = *run.scene;
  const auto& seeded = scene.coupling_stage()->particles();
  // The FEM mass of the moving materials (meshes/sites/README.md: ash 2542 m2 of 1631.0
  // kg/m3, starter dyke 250 m2 of 1987.8, raises 140 m2 of 1834.9; straight edges, so exact).
  double mass = 0;
  for (double m : seeded.mass) mass += m;
  const double pond_mass = 2542.0 * 1631.0 + 250.0 * 1987.8 + 140.0 * 1834.9;
  EXPECT_NEAR(mass, pond_mass, 1e-9 * pond_mass);
  // Near x = 0, the middle of the pond (no flow across it), the water in the ash stands at the
  // pond's level: hydrostatic to z = 18 m within 1 % of rho_w g 18 (measured 0.43 % out to
  // x = 25 m: the slow flow down into the foundation). Towards the drained dykes the head falls
  // (by 1.9 m at the base at x = 100 m). The trigger raises the pond by 1 m, and wherever the
  // ash is saturated in both states the steady flow is linear in the heads: u rises by rho_w g
  // 1 m, within 1 % (measured 0.37 %), out to x = 100 m.
  const double g = 9.81, rho_w = 1000, p18 = rho_w * g * 18, rise = rho_w * g * 1;
  double u_error = 0, rise_error = 0;
  std::size_t n_middle = 0, n_far = 0;
  for (std::size_t p = 0; p < seeded.size(); ++p) {
    const double x = seeded.position[2 * p], y = seeded.position[2 * p + 1];
    if (seeded.material[p] != 0 || x > 100) continue;  // ash
    ++n_far;
    rise_error = std::max(
        rise_error, std::abs(seeded.pore_pressure_trigger[p] - seeded.pore_pressure[p] - rise) / rise);
    if (x > 25) continue;
    ++n_middle;
    u_error = std::max(u_error, std::abs(seeded.pore_pressure[p] - rho_w * g * (18 - y)) / p18);
  }
  ASSERT_GT(n_middle, 300u);
  ASSERT_GT(n_far, 1000u);
  EXPECT_LT(u_error, 0.01);
  EXPECT_LT(rise_error, 0.01);

  std::ifstream in(run.output_dir + "/run.json");
  const nlohmann::json record = nlohmann::json::parse(in);
  const auto& fem = record["stages"]["fem"];
  EXPECT_EQ(fem["status"].get<std::string>(), "finished");
  // The mapped state, 3 s without the trigger: the median drift and the displacement.
  const auto& rest = record["stages"]["coupling"]["at rest"];
  EXPECT_LT(rest["median stress drift / |sigma_v| (below 3 dp)"].get<double>(), 0.02);
  EXPECT_LT(rest["largest displacement [m]"].get<double>(), 0.1);

  // The raises, standing on the liquefied ash, slump and spread past the starter dyke's toe
  // (10.4 m) and come to rest (at 32.5 s), nothing leaves the domain, and the mass never moves
  // faster than a free fall from the pond's height, sqrt(2 g 19) = 19.3 m/s: the mixture cannot
  // gain energy. A pore pressure carried unchanged with the particles broke that bound (27 m/s
  // at 35 s). Bounds of the runout: beyond two spacings (the raises fail), and within the
  // reach of a mass that has only the residual friction of the liquefied ash, H / tan 5 deg =
  // 206 m for the 18 m of ash.
  const auto& sph_record = record["stages"]["sph"];
  EXPECT_EQ(sph_record["status"].get<std::string>(), "at rest");
  EXPECT_EQ(sph_record["report"]["particles removed"].get<long>(), 0);
  const auto& rows = scene.sph_stage()->summary().rows();
  ASSERT_FALSE(rows.empty());
  double v_max = 0;
  for (const auto& row : rows) v_max = std::max(v_max, row[5]);
  EXPECT_LT(v_max, std::sqrt(2 * g * 19));
  const double runout = rows.back()[10];
  EXPECT_GT(runout, 2.0);
  EXPECT_LT(runout, 18.0 / std::tan(5.0 * 3.14159265358979323846 / 180));
}
