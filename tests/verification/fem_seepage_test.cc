// Dam with a horizontal toe drain (Kozeny 1931) on the coarsest mesh (0.5 m cells): the
// discharge and the phreatic line within the 2 %.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "../mpi_environment.h"
#include "fem_init/fem_stage.h"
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
