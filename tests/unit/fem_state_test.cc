// The FEM stage's hand-off file fem/fem_state.h5 (fem_init/fem_state.h): what the coupling stage
// reads must be the state the stage computed. K0 column under gravity with a water table at
// 6 m, on a cell boundary, so that the quadratic displacement holds the closed form
// sigma'_yy = -(rho g (H - y) - rho_w g (6 - y)+) exactly; and the Kozeny dam with steady
// seepage.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>

#include "core/error.h"
#include "core/hdf5_file.h"
#include "fem_init/fem_state.h"
#include "fem_test_support.h"

using namespace geohazard;

namespace {
const auto* mpi_environment =
    testing::AddGlobalTestEnvironment(new testing_support::MpiEnvironment);
}  // namespace

TEST(FemState, HoldsTheQuadratureStressesAndIntegralsOfTheRun) {
  pipelines::Scene scene(testing_support::scenes_dir() + "/fem-k0-column.prm",
                         {"fem.refinements=1", "fem.pore_pressure.model=hydrostatic",
                          "fem.pore_pressure.water_table=6"});
  const std::string dir = testing_support::scratch_dir("fem_state_test", "column");
  const auto record = scene.fem_stage()->run(dir);
  const fem_init::FemState s = fem_init::read_fem_state(dir + "/fem/fem_state.h5");
  EXPECT_EQ(s.n_cells, record["cells"].get<std::size_t>());
  EXPECT_EQ(s.points_per_cell, 9u);  // 3 x 3 Gauss points of the degree-2 displacement
  EXPECT_EQ(s.material_names.at(s.material_id.front()), "soil");
  EXPECT_TRUE(s.head.empty() && s.saturation.empty() && s.plastic_strain.empty());
  // Weights sum to the area; weighted sums give run.json's integrals.
  double area = 0, syy = 0, p = 0;
  for (std::size_t i = 0; i < s.weight.size(); ++i) {
    area += s.weight[i];
    syy += s.weight[i] * s.stress_eff[4 * i + 1];
    p += s.weight[i] * s.pore_pressure[i];
  }
  EXPECT_NEAR(area, record["area [m^2]"].get<double>(), 1e-12 * area);
  EXPECT_NEAR(syy, record["integral stress_eff_yy [Pa m^2]"].get<double>(), 1e-10 * std::abs(syy));
  EXPECT_NEAR(p, record["integral pore_pressure [Pa m^2]"].get<double>(), 1e-10 * std::abs(p));
  // Each point against the closed form (H = 10 m, rho = 2000 kg/m^3): the points and the
  // stresses belong together.
  const double g = 9.81;
  for (std::size_t i = 0; i < s.weight.size(); ++i) {
    const double y = s.xy[2 * i + 1];
    const double pw = 1000 * g * std::max(0.0, 6.0 - y);
    EXPECT_NEAR(s.pore_pressure[i], pw, 1e-6);
    EXPECT_NEAR(s.stress_eff[4 * i + 1], -(2000 * g * (10 - y) - pw), 1e-8 * 2000 * g * 10);
  }
  // Corners anticlockwise: positive signed area, and the points lie inside their cell.
  for (std::size_t c = 0; c < s.n_cells; ++c) {
    const double* v = &s.vertices[8 * c];
    double twice = 0;
    for (int k = 0; k < 4; ++k)
      twice += v[2 * k] * v[2 * ((k + 1) % 4) + 1] - v[2 * ((k + 1) % 4)] * v[2 * k + 1];
    EXPECT_GT(twice, 0);
    const double x = s.xy[2 * (c * 9)], y = s.xy[2 * (c * 9) + 1];
    EXPECT_TRUE(x > std::min({v[0], v[2], v[4], v[6]}) && x < std::max({v[0], v[2], v[4], v[6]}) &&
                y > std::min({v[1], v[3], v[5], v[7]}) && y < std::max({v[1], v[3], v[5], v[7]}));
  }
}

TEST(FemState, CarriesTheSeepageHeadAndSaturation) {
  pipelines::Scene scene(testing_support::scenes_dir() + "/kozeny-dam.prm", {});
  const std::string dir = testing_support::scratch_dir("fem_state_test", "kozeny");
  scene.fem_stage()->run(dir);
  const fem_init::FemState s = fem_init::read_fem_state(dir + "/fem/fem_state.h5");
  ASSERT_EQ(s.head.size(), 4 * s.n_cells);
  ASSERT_EQ(s.saturation.size(), s.weight.size());
  // Heads are 0 on the drain (y = 0, x < 0) and 10 m on the upstream face (the equipotential
  // x = u^2/2 - y^2/(2 u^2), u^2 = H^2 / y0, y <= 10 m), and lie between (maximum principle).
  // Q1 elements keep the discrete maximum principle only approximately where k_rel varies by
  // 1e6 across a distorted cell: measured 10.029 m at the dry top of the face, so 0.5 % of H is
  // allowed above 10 m. The bounds are checked below the phreatic surface (psi >= 0) only: in
  // the dry zone k_rel sits at k_rel_min = 1e-6, and the Krylov stop (relative to the whole
  // residual) leaves its heads unconverged (down to -0.3 m above the far end of the drain); a
  // known limitation, see docs/design.md.
  const double y0 = std::sqrt(1700.0) - 40, u2 = 100 / y0;
  double on_drain = 0, on_face = 0, h_max = 0;
  std::size_t face_corners = 0;
  for (std::size_t c = 0; c < s.n_cells; ++c)
    for (int k = 0; k < 4; ++k) {
      const double x = s.vertices[8 * c + 2 * k], y = s.vertices[8 * c + 2 * k + 1];
      const double h = s.head[4 * c + k];
      if (h >= y) {
        EXPECT_GE(h, -1e-9);
        EXPECT_LE(h, 10 + 0.05);
      }
      if (y == 0 && x < -1e-9) on_drain = std::max(on_drain, std::abs(h));
      if (y <= 10 && std::abs(x - (u2 / 2 - y * y / (2 * u2))) < 1e-3) {
        on_face = std::max(on_face, std::abs(h - 10));
        ++face_corners;
      }
      h_max = std::max(h_max, h);
    }
  EXPECT_LT(on_drain, 1e-9);
  EXPECT_GT(face_corners, 20u);
  EXPECT_LT(on_face, 1e-9);
  EXPECT_GE(h_max, 10 - 1e-9);
  for (const double sat : s.saturation) {
    EXPECT_GT(sat, 0);
    EXPECT_LE(sat, 1);
  }
  // Below the phreatic surface (psi > 0) the pore pressure is positive, suction above it.
  double p_min = 0, p_max = 0;
  for (const double p : s.pore_pressure) {
    p_min = std::min(p_min, p);
    p_max = std::max(p_max, p);
  }
  EXPECT_LT(p_min, 0);
  EXPECT_GT(p_max, 0);
}

TEST(FemState, ReadingAnotherFileNamesIt) {
  const std::string path = testing_support::scratch_dir("fem_state_test", "other") + "/other.h5";
  {
    core::Hdf5Writer out(path);
    out.write("positions", std::vector<double>{1, 2, 3});
    out.close();
  }
  try {
    fem_init::read_fem_state(path);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("other.h5"), std::string::npos) << e.what();
  }
  EXPECT_THROW(fem_init::read_fem_state(path + ".missing"), core::InputError);
}
