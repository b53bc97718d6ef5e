// The FEM K0 column carried into SPH in one run (fem, coupling, sph): the mapped stress against
// the closed form, the particle mass against the FEM mass, and the mapped state at rest.
#include <gtest/gtest.h>

#include "pipelines/verify/coupled_column.h"

using namespace geohazard::pipelines;

TEST(CoupledColumn, MappedStateMatchesTheClosedFormAndStaysAtRest) {
  VerifyOptions options;
  options.scenes_dir = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes";
  options.output_dir = testing::TempDir() + "/coupled-k0-column";
  options.plots = false;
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
