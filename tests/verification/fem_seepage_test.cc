// Dam with a horizontal toe drain (Kozeny 1931) on the coarsest mesh (0.5 m cells): the
// discharge and the phreatic line within the 2 %; an earth dam with a clay core: mass
// conservation through the transient march.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "../mpi_environment.h"
#include "fem_init/fem_stage.h"
#include "pipelines/scene.h"
#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {
int verify_fem_kozeny(const VerifyOptions& options);
}

using namespace geohazard::pipelines;

namespace {
const auto* mpi_environment =
    testing::AddGlobalTestEnvironment(new geohazard::testing_support::MpiEnvironment);
}  // namespace

TEST(FemSeepage, KozenyToeDrainDischargeAndPhreaticLine) {
  VerifyOptions options;
  options.levels = 1;
  options.plots = false;
  options.output_dir = testing::TempDir() + "/fem-kozeny";
  options.scenes_dir = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes";
  EXPECT_EQ(verify_fem_kozeny(options), 0);
  // The table's row: level, size, cells, dofs, wall, q, q_K, q error, line error, points.
  std::ifstream in(options.output_dir + "/fem-kozeny.csv");
  std::string header, row;
  ASSERT_TRUE(std::getline(in, header) && std::getline(in, row));
  std::vector<double> v;
  std::stringstream s(row);
  for (std::string cell; std::getline(s, cell, ',');) v.push_back(std::stod(cell));
  ASSERT_GE(v.size(), 10u);
  EXPECT_NEAR(v[5], 1.2311e-6, 0.02 * 1.2311e-6);  // measured +0.73 % (the capillary fringe)
  EXPECT_LT(v[8], 0.02);                           // measured 0.84 % of H
  EXPECT_GT(v[9], 50);                             // the line was found along the dam
}

TEST(FemSeepage, EarthDamWithCoreConservesMass) {
  // A core/shell conductivity contrast of 1e-3 (earth-dam-seepage.prm): what the reservoir lets
  // in leaves through the downstream face and ground, each node's reaction counted once where
  // the two seepage faces meet at the toe.
  Scene scene(std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/earth-dam-seepage.prm", {});
  const auto record = scene.fem_stage()->run(testing::TempDir() + "/earth-dam-seepage");
  const auto& s = record["seepage"];
  const double in = s["inflow upstream_below_water [m^2/s]"].get<double>() +
                    s["inflow left_below_water [m^2/s]"].get<double>();
  const double out = -(s["inflow downstream [m^2/s]"].get<double>() +
                       s["inflow downstream_ground [m^2/s]"].get<double>());
  EXPECT_GT(in, 0);
  EXPECT_NEAR(out, in, 1e-6 * in);  // the nonlinear stop is 1e-8 of the head range
  // Water reaches the downstream side: a wetted seepage face.
  EXPECT_GT(s["seepage face wetted length [m]"].get<double>(), 0);
}
