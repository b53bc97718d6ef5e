// Geostatic stresses of the FEM stage against closed forms: gravity loading of a confined column
// with a water table, the K0 procedure in two layers, and its refusal of sloping ground.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "fem_test_support.h"
#include "test_support.h"

using namespace geohazard;

namespace {

const auto* mpi_environment =
    testing::AddGlobalTestEnvironment(new testing_support::MpiEnvironment);

std::string scratch(const std::string& name) {
  return testing_support::scratch_dir("fem_geostatic_test", name);
}

constexpr double g = 9.81;

}  // namespace

// Laterally confined column (H = 10 m, rho = 2000 kg/m^3, nu = 0.3), water table at 6 m (on a
// mesh line, so the kinked effective stress is still piecewise linear): sigma_yy = -rho g (H - y),
// p = rho_w g (6 - y)+, sigma'_yy = sigma_yy + p, sigma'_xx = sigma'_zz = nu/(1 - nu) sigma'_yy.
// Degree-2 elements hold this exactly, so only the CG tolerance (1e-12) and round-off remain:
// 1e-9 of rho g H.
TEST(FemGeostatic, GravityLoadingOfAConfinedColumnWithAWaterTable) {
  pipelines::Scene scene(testing_support::scenes_dir() + "/fem-k0-column.prm",
                         {"fem.refinements=1", "fem.pore_pressure.model=hydrostatic",
                          "fem.pore_pressure.water_table=6"});
  scene.fem_stage()->run(scratch("column"));
  const auto q = scene.fem_stage()->quadrature_stresses();
  ASSERT_GT(q.size(), 0u);
  const double H = 10, rho = 2000, K0 = 0.3 / 0.7, scale = rho * g * H;
  double worst = 0;
  for (std::size_t i = 0; i < q.size(); i += 7) {
    const double y = q[i + 1];
    const double p = 1000 * g * std::max(0.0, 6 - y);
    const double sv = -rho * g * (H - y) + p;
    EXPECT_NEAR(q[i + 6], p, 1e-12 * scale);
    const double exact[4] = {K0 * sv, sv, K0 * sv, 0};
    for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(q[i + 2 + k] - exact[k]) / scale);
  }
  EXPECT_LT(worst, 1e-9);
}

// The same column under 4 m of free water (a reservoir over level ground): water table and free
// water level at 14 m, the top loaded with the water pressure (fem.water_loads). The effective
// stress is the buoyant weight alone, sigma'_yy = -(rho - rho_w) g (H - y), zero at the top
// under the water, and the total stress carries the water above, sigma_yy = -rho_w g 4 -
// rho g (H - y). Without the load the weak form leaves the total traction zero on the top, and
// the face takes the pore pressure rho_w g 4 as an effective tension. Gravity loading (elastic
// and elasto-plastic) and the K0 procedure.
TEST(FemGeostatic, AColumnUnderFreeWaterCarriesTheWaterLoad) {
  const double H = 10, rho = 2000, rho_w = 1000, K0 = 0.3 / 0.7, scale = rho * g * H;
  auto worst_error = [&](const std::vector<std::string>& set, const std::string& name,
                         double* top_stress) {
    std::vector<std::string> all = {"fem.refinements=1", "fem.pore_pressure.model=hydrostatic",
                                    "fem.pore_pressure.water_table=14"};
    all.insert(all.end(), set.begin(), set.end());
    pipelines::Scene scene(testing_support::scenes_dir() + "/fem-k0-column.prm", all);
    scene.fem_stage()->run(scratch(name));
    const auto q = scene.fem_stage()->quadrature_stresses();
    EXPECT_GT(q.size(), 0u);
    double worst = 0, top_y = -1;
    for (std::size_t i = 0; i < q.size(); i += 7) {
      const double y = q[i + 1];
      const double p = rho_w * g * (14 - y);
      const double sv = -(rho - rho_w) * g * (H - y);
      EXPECT_NEAR(q[i + 6], p, 1e-12 * scale);
      const double exact[4] = {K0 * sv, sv, K0 * sv, 0};
      for (int k = 0; k < 4; ++k) worst = std::max(worst, std::abs(q[i + 2 + k] - exact[k]) / scale);
      if (y > top_y) {
        top_y = y;
        *top_stress = q[i + 3];
      }
    }
    return worst;
  };
  double top = 0;
  EXPECT_LT(worst_error({"fem.water_loads=top: level 14"}, "gravity", &top), 1e-9);
  EXPECT_LT(top, 0.0);  // compression just below the submerged top
  EXPECT_LT(worst_error({"fem.water_loads=top: level 14", "fem.geostatic.method=k0"}, "k0", &top),
            1e-12);
  // Elasto-plastic gravity loading (Mohr-Coulomb, phi' = 30 deg: K0 = 0.43 stays above K_a =
  // 0.33, so the column stays elastic) loads the water with the weight, to the Newton tolerance.
  EXPECT_LT(worst_error({"fem.water_loads=top: level 14",
                         "fem.materials=soil: rho = 2000, E = 1e7, nu = 0.3, model = mohr_coulomb, "
                         "c = 0, phi = 30"},
                        "plastic", &top),
            1e-6);
  // Without the water load: the top point carries about +rho_w g 4 of effective tension.
  const double off = worst_error({}, "unloaded", &top);
  EXPECT_GT(off, 0.1 * rho_w * g * 4 / scale);
  EXPECT_GT(top, 0.5 * rho_w * g * 4);
}

// K0 procedure in two horizontal layers (fem_two_layers.geo: clay 0-1 m, soil 1-2 m): the
// vertical stress is the weight of the layers above, sigma'_h = K0 sigma'_v with each layer's K0.
TEST(FemGeostatic, K0ProcedureInTwoLayers) {
  pipelines::Scene scene(
      testing_support::bad_scenes_dir() + "/fem_reference.prm",
      {"fem.mesh=" + testing_support::bad_scenes_dir() + "/fem_two_layers.geo",
       "fem.materials=soil: rho = 2000, K0 = 0.5; clay: rho = 1800, K0 = 0.6",
       "fem.geostatic.method=k0"});
  scene.fem_stage()->run(scratch("layers"));
  const auto q = scene.fem_stage()->quadrature_stresses();
  ASSERT_GT(q.size(), 0u);
  for (std::size_t i = 0; i < q.size(); i += 7) {
    const double y = q[i + 1];
    const double sv = -(2000 * g * (2 - std::max(y, 1.0)) + 1800 * g * std::max(0.0, 1 - y));
    const double K0 = y > 1 ? 0.5 : 0.6;
    EXPECT_NEAR(q[i + 3], sv, 1e-12 * 2000 * g * 2) << "y = " << y;
    EXPECT_NEAR(q[i + 2], K0 * sv, 1e-12 * 2000 * g * 2) << "y = " << y;
    EXPECT_NEAR(q[i + 4], K0 * sv, 1e-12 * 2000 * g * 2) << "y = " << y;
  }
}

TEST(FemGeostatic, K0ProcedureRefusesSlopingGround) {
  const std::string dir = scratch("slope");
  const std::string geo = dir + "/slope.geo";
  std::ofstream(geo) << R"(
Point(1) = {0, 0, 0, 1}; Point(2) = {10, 0, 0, 1}; Point(3) = {10, 2, 0, 1}; Point(4) = {0, 5, 0, 1};
Line(1) = {1, 2}; Line(2) = {2, 3}; Line(3) = {3, 4}; Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4}; Plane Surface(1) = {1};
Physical Surface("soil") = {1}; Physical Curve("base") = {1};
Physical Curve("left") = {4}; Physical Curve("right") = {2};
)";
  // Rejected while the scene is read, before anything is written.
  const std::string msg = testing_support::input_error_message([&] {
    pipelines::Scene scene(testing_support::bad_scenes_dir() + "/fem_reference.prm",
                           {"fem.mesh=" + geo, "fem.geostatic.method=k0"});
  });
  EXPECT_NE(msg.find("level ground"), std::string::npos) << msg;
  EXPECT_NE(msg.find("fem.geostatic.method"), std::string::npos) << msg;
}
