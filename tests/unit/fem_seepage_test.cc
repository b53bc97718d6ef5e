// Steady seepage of the FEM stage against closed forms, on the coarsest meshes: the rectangular
// dam of charny-dam.prm (K = 1e-4 m/s, h1 = 10 m, h2 = 2 m, L = 50 m and 10 m; 0.5 m cells) and
// the unsaturated Gardner column of gardner-column.prm.
#include <gtest/gtest.h>

#include <cmath>

#include "fem_test_support.h"

using namespace geohazard;

namespace {
const auto* mpi_environment =
    testing::AddGlobalTestEnvironment(new testing_support::MpiEnvironment);

nlohmann::ordered_json run_fem(const std::string& scene_file, const std::vector<std::string>& set,
                               const std::string& name) {
  pipelines::Scene scene(testing_support::scenes_dir() + "/" + scene_file, set);
  return scene.fem_stage()->run(testing_support::scratch_dir("fem_seepage_test", name));
}
}  // namespace

TEST(FemSeepage, RectangularDamDischargeIsConservedAndMatchesCharny) {
  const auto record = run_fem("charny-dam.prm", {}, "charny");
  const auto& s = record["seepage"];
  const double q_in = s["inflow upstream [m^2/s]"].get<double>();
  const double q_out = -(s["inflow downstream [m^2/s]"].get<double>() +
                         s["inflow face [m^2/s]"].get<double>());
  // Mass balance of the converged solution: the reactions sum to zero up to the Krylov and
  // nonlinear tolerances.
  EXPECT_NEAR(q_out, q_in, 1e-6 * q_in);
  // Charny: q = K (h1^2 - h2^2) / (2 L) = 9.6e-5 m^2/s exactly; the 1 %. Measured
  // +0.50 %: the capillary fringe of the van Genuchten curve (g_a = 20 1/m) carries flow above
  // the phreatic surface (+1.0 % with g_a = 10).
  EXPECT_NEAR(q_in, 9.6e-5, 0.01 * 9.6e-5);
}

TEST(FemSeepage, ShortDamHasASeepageFaceAndCharnyDischarge) {
  const auto record =
      run_fem("charny-dam.prm", {"fem.mesh=../../meshes/verification/charny_dam_short.geo"},
              "charny-short");
  const auto& s = record["seepage"];
  const double q = s["inflow upstream [m^2/s]"].get<double>();
  EXPECT_NEAR(q, 4.8e-4, 0.01 * 4.8e-4);  // Charny, L = 10 m
  // At L / h1 = 1 the phreatic surface leaves the dam above the tailwater (h2 = 2 m): a wetted
  // face with outflow.
  EXPECT_GT(s["seepage face wetted length [m]"].get<double>(), 0.4);
  EXPECT_GT(s["seepage face exit height [m]"].get<double>(), 2.4);
  EXPECT_LT(s["inflow face [m^2/s]"].get<double>(), -0.1 * q);
}

TEST(FemSeepage, NewtonAndPicardGiveTheSameHead) {
  const auto newton = run_fem("charny-dam.prm", {"fem.seepage.method=newton"}, "newton");
  const auto picard = run_fem("charny-dam.prm", {"fem.seepage.method=picard"}, "picard");
  const double qn = newton["seepage"]["inflow upstream [m^2/s]"].get<double>();
  const double qp = picard["seepage"]["inflow upstream [m^2/s]"].get<double>();
  // Both stop at a head change of 1e-8 of the range: the discharges agree far inside that.
  EXPECT_NEAR(qn, qp, 1e-6 * qp);
  EXPECT_GT(newton["seepage"]["newton steps"].get<int>(), 0);
  EXPECT_LT(newton["seepage"]["iterations"].get<int>(), picard["seepage"]["iterations"].get<int>() + 10);
}

TEST(FemSeepage, GardnerColumnFollowsTheClosedForm) {
  // psi(z) = ln[r/K_s + (1 - r/K_s) exp(-alpha z)] / alpha, alpha = 1 1/m, r/K_s = 0.1.
  pipelines::Scene scene(testing_support::scenes_dir() + "/gardner-column.prm",
                         {"fem.refinements=1"});  // 0.5 m cells
  const auto record = scene.fem_stage()->run(testing_support::scratch_dir("fem_seepage_test", "gardner"));
  const auto heads = scene.fem_stage()->nodal_heads();
  ASSERT_FALSE(heads.empty());
  double error = 0;
  for (std::size_t i = 0; i + 2 < heads.size(); i += 3) {
    const double z = heads[i + 1], psi = heads[i + 2] - z;
    error = std::max(error, std::abs(psi - std::log(0.1 + 0.9 * std::exp(-z))));
  }
  // The 1 % of |psi(top)| = 2.30 m; measured 0.30 % on this mesh, falling as h^2.
  EXPECT_LT(error, 0.01 * 2.3025);
  // Steady: what rains in at the top leaves through the water table.
  EXPECT_NEAR(record["seepage"]["inflow base [m^2/s]"].get<double>(), -1e-6, 1e-12);
}
