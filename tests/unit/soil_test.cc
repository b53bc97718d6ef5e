// The SPH soil module (sph/soil.h) against exact properties: the corrected velocity gradient of
// a linear field, zero force from a uniform stress, momentum conservation of the pair forces,
// the elastic stress update and its objectivity, the time step closed form, the report of
// every stabilisation switch, and the wall conditions (free slip, Coulomb friction).
#include "sph/soil.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include <cmath>
#include <filesystem>
#include <map>
#include <random>

#include "core/hdf5_file.h"
#include "core/parameters.h"
#include "sph/cell_grid.h"
#include "sph/geometry.h"
#include "sph/neighbour_list.h"
#include "tests/unit/soil_test_support.h"

using namespace geohazard;
using namespace geohazard::sph;
using namespace geohazard::sph::soil_test;

TEST(Soil, CorrectedVelocityGradientOfALinearFieldIsExactEverywhere) {
  // grad v of v = A x: with the kernel-gradient correction L_i the SPH gradient is exact for
  // linear fields at every particle, free surface included (Bonet & Lok 1999); round-off only.
  for (int dim : {2, 3}) {
    const Environment env = environment(dim);
    SoilModule soil(soil_parameters(with(elastic, {{"sph.soil.kernel_correction", "true"}})), env);
    Block b = make_block(env, soil, dim == 2 ? 12 : 7);
    const double A[3][3] = {{0.3, -1.2, 0.5}, {0.7, 0.1, -0.4}, {0.2, 0.9, -0.6}};
    double* v = b.ps.data(Field::velocity);
    const double* x = b.ps.data(Field::position);
    for (std::size_t i = 0; i < b.ps.size(); ++i)
      for (int a = 0; a < dim; ++a) {
        v[dim * i + a] = 0;
        for (int c = 0; c < dim; ++c) v[dim * i + a] += A[a][c] * x[dim * i + c];
      }
    soil.configuration_rates(b.ps, b.neighbours);
    const double* G = b.ps.data(Field::velocity_gradient);
    for (std::size_t i = 0; i < b.ps.size(); ++i)
      for (int a = 0; a < dim; ++a)
        for (int c = 0; c < dim; ++c)
          ASSERT_NEAR(G[9 * i + 3 * a + c], A[a][c], 1e-10) << dim << "D particle " << i;
    // The continuity rate follows: drho/dt = -rho tr(A).
    double trA = 0;
    for (int a = 0; a < dim; ++a) trA += A[a][a];
    for (std::size_t i = 0; i < b.ps.size(); ++i)
      EXPECT_NEAR(b.ps.data(Field::density_rate)[i], -soil.density() * trA, 1e-9 * soil.density());
  }
}

TEST(Soil, UncorrectedGradientIsExactOnlyUpToTheLatticeSumInTheInterior) {
  // Without correction an interior particle sees the lattice sum c = sum V_j (-F) x^2 (0.992 for
  // Wendland C2 at h = 1.414 dp) times A; near the free surface the kernel is cut.
  const Environment env = environment(2);
  SoilModule soil(soil_parameters(elastic), env);
  Block b = make_block(env, soil, 12);
  double* v = b.ps.data(Field::velocity);
  const double* x = b.ps.data(Field::position);
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    v[2 * i] = x[2 * i + 1];  // simple shear dv_x/dy = 1
    v[2 * i + 1] = 0;
  }
  soil.configuration_rates(b.ps, b.neighbours);
  const double* G = b.ps.data(Field::velocity_gradient);
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    if (!b.interior(i, 2)) continue;
    EXPECT_NEAR(G[9 * i + 1], 1.0, 0.01);
    EXPECT_NEAR(G[9 * i + 0], 0.0, 1e-12);
    EXPECT_NEAR(G[9 * i + 3], 0.0, 1e-12);
  }
}

TEST(Soil, FreeSlipWallIsAPlaneOfSymmetryOfTheVelocityGradient) {
  // A soil block against one free-slip wall (the face x = 0) under v = (a x, b y), a field the
  // mirror x -> -x maps onto itself (v_x odd, v_y even). Each wall particle lends the velocity
  // of the soil at its image with v_x reversed, so a particle next to the wall sees the same
  // field in its whole support as an interior one: its SPH gradient equals the interior value
  // (lattice sum included) to round-off, where a wall at rest in the normal direction, or a
  // tangential velocity copied from the particle itself, cuts the kernel.
  const Environment env = environment(2);
  SoilModule soil(soil_parameters(with(elastic, {{"sph.soil.wall_condition", "free_slip"}})), env);
  const int n = 16;
  TankGeometry g;
  g.dim = 2;
  g.tank.upper = {n * env.dp, n * env.dp, 0};
  g.walled = {true, false, false, false, false, false};
  g.fluid = {g.tank};
  g.wall_layers = 3;
  ParticleSet ps(2);
  for (Field f : soil.fields()) ps.require(f);
  fill_particles(g, env.dp, {soil.density()}, 0.0, ps);
  fill_wall_fields(g, ps);
  CellGrid grid;
  grid.setup(2, {{-4 * env.dp, -env.dp, 0}}, {{(n + 1) * env.dp, (n + 1) * env.dp, 1}},
             2.0 * env.h);
  grid.sort(ps);
  NeighbourList nl;
  nl.build(ps, grid, 2.0 * env.h);
  const double a = 0.3, b = -0.7;
  double* v = ps.data(Field::velocity);
  const double* x = ps.data(Field::position);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    const bool soil_i = ps.kind()[i] == Kind::fluid;
    v[2 * i] = soil_i ? a * x[2 * i] : 0.0;
    v[2 * i + 1] = soil_i ? b * x[2 * i + 1] : 0.0;
  }
  soil.configuration_rates(ps, nl);
  // The wall particles lend the mirrored lattice velocity exactly.
  const double* vw = ps.data(Field::wall_velocity);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind()[i] != Kind::wall || x[2 * i + 1] < 0 || x[2 * i + 1] > n * env.dp) continue;
    EXPECT_NEAR(vw[2 * i], a * x[2 * i], 1e-15) << i;
    EXPECT_NEAR(vw[2 * i + 1], b * x[2 * i + 1], 1e-15) << i;
  }
  // Rows away from the top and bottom free surfaces: every column, the wall columns included,
  // has the gradient of the middle column.
  const double* G = ps.data(Field::velocity_gradient);
  auto at = [&](int col, int row) {
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind()[i] == Kind::fluid && std::lround(x[2 * i] / env.dp - 0.5) == col &&
          std::lround(x[2 * i + 1] / env.dp - 0.5) == row)
        return i;
    ADD_FAILURE() << "no particle at column " << col << ", row " << row;
    return std::size_t(0);
  };
  int checked = 0;
  for (int row = 3; row < n - 3; ++row) {
    const std::size_t mid = at(n / 2, row);
    EXPECT_NEAR(G[9 * mid + 0], a, 0.01 * std::abs(a));  // the lattice sum, 0.992
    for (int col = 0; col < 3; ++col) {
      const std::size_t i = at(col, row);
      for (int c = 0; c < 4; ++c)
        EXPECT_NEAR(G[9 * i + (c / 2) * 3 + c % 2], G[9 * mid + (c / 2) * 3 + c % 2], 1e-12)
            << "column " << col << ", row " << row << ", component " << c;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 3 * (n - 6));
}

TEST(Soil, UniformStressExertsNoForceInTheInteriorAndConservesMomentum) {
  for (const char* correction : {"false", "true"}) {
    const Environment env = environment(2);
    SoilModule soil(soil_parameters(with(elastic, {{"sph.soil.kernel_correction", correction},
                                                   {"sph.soil.artificial_stress", "true"}})),
                    env);
    Block b = make_block(env, soil, 14);
    // The corrected gradient uses (L_i + L_j)/2: a uniform stress gives no force where every
    // neighbour's own support is full too (two support widths from the surface).
    const int layers = std::string(correction) == "true" ? 5 : 2;
    double* s = b.ps.data(Field::stress);
    double* v = b.ps.data(Field::velocity);
    for (std::size_t i = 0; i < b.ps.size(); ++i) {
      s[6 * i + 0] = -2e4;
      s[6 * i + 1] = 3e4;  // tensile: the artificial stress is active
      s[6 * i + 3] = 5e3;
      v[2 * i] = 0.01 * std::sin(17.0 * i);  // random-ish motion for the viscosity
      v[2 * i + 1] = 0.01 * std::cos(11.0 * i);
    }
    soil.prepare(b.ps, b.neighbours);
    soil.interact(b.ps, b.neighbours);
    const double* a = b.ps.data(Field::acceleration);
    const double* m = b.ps.data(Field::mass);
    // Momentum: pair forces are antisymmetric, so sum m_i a_i = 0 to round-off. The scale is
    // sum |m a| of one particle's pair terms: sigma / (rho dp) per particle.
    const double scale = 3e4 / (soil.density() * env.dp) * m[0] * b.ps.size();
    double px = 0, py = 0;
    for (std::size_t i = 0; i < b.ps.size(); ++i) {
      px += m[i] * a[2 * i];
      py += m[i] * a[2 * i + 1];
    }
    EXPECT_NEAR(px, 0, 1e-12 * scale) << correction;
    EXPECT_NEAR(py, 0, 1e-12 * scale) << correction;
    // With v = 0 a uniform stress gives zero interior force (lattice symmetry).
    for (std::size_t i = 0; i < b.ps.size(); ++i) v[2 * i] = v[2 * i + 1] = 0;
    soil.prepare(b.ps, b.neighbours);
    soil.interact(b.ps, b.neighbours);
    for (std::size_t i = 0; i < b.ps.size(); ++i) {
      if (!b.interior(i, layers)) continue;
      EXPECT_NEAR(a[2 * i], 0, 1e-9 * 3e4 / (soil.density() * env.dp)) << correction;
      EXPECT_NEAR(a[2 * i + 1], 0, 1e-9 * 3e4 / (soil.density() * env.dp)) << correction;
    }
  }
}

TEST(Soil, ArtificialStressActsOnTheTensilePrincipalStressesAlone) {
  // R = -epsilon / rho^2 sum_k <sigma_k>+ n_k n_k^T over the in-plane principal stresses and
  // directions (Gray, Monaghan & Swift 2001), R_zz from sigma_zz: against Eigen's eigen
  // decomposition, for random states and the special ones (isotropic, pure shear, a principal
  // axis along x or y, all compressive).
  const Environment env = environment(2);
  const double eps = 0.5;
  SoilModule soil(soil_parameters(with(elastic, {{"sph.soil.artificial_stress", "true"},
                                                 {"sph.soil.artificial_stress_epsilon", "0.5"}})),
                  env);
  Block b = make_block(env, soil, 12);
  std::mt19937 rng(5u);
  std::uniform_real_distribution<double> u(-1, 1);
  const double special[][4] = {{3e4, 3e4, 0, 1e4},     {-2e4, -2e4, 0, -1e4}, {0, 0, 2e4, 0},
                               {4e4, -1e4, 0, 2e4},    {-1e4, 4e4, 0, -3e4},  {-3e4, -1e4, 0, 0},
                               {1e4, 1e4, 1e3, 1e4}};
  const std::size_t n = b.ps.n_active();
  double* s = b.ps.data(Field::stress);
  double* rho = b.ps.data(Field::density);
  for (std::size_t i = 0; i < n; ++i) {
    double* si = s + 6 * i;
    const std::size_t k = i % 16;
    if (k < 7) {
      si[0] = special[k][0], si[1] = special[k][1], si[3] = special[k][2], si[2] = special[k][3];
    } else {
      si[0] = 3e4 * u(rng), si[1] = 3e4 * u(rng), si[3] = 2e4 * u(rng), si[2] = 1e4 * u(rng);
    }
    rho[i] = soil.density() * (1 + 0.01 * u(rng));
  }
  soil.prepare(b.ps, b.neighbours);
  const double* R = b.ps.data(Field::artificial_stress);
  int tensile = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const double* si = s + 6 * i;
    Eigen::Matrix2d t;
    t << si[0], si[3], si[3], si[1];
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(t);
    const double f = -eps / (rho[i] * rho[i]);
    Eigen::Matrix2d expected = Eigen::Matrix2d::Zero();
    for (int k = 0; k < 2; ++k)
      if (es.eigenvalues()(k) > 0)
        expected += f * es.eigenvalues()(k) * es.eigenvectors().col(k) *
                    es.eigenvectors().col(k).transpose();
    tensile += expected.norm() > 0;
    const double scale = std::abs(f) * t.norm();
    EXPECT_NEAR(R[6 * i + 0], expected(0, 0), 1e-12 * scale) << "particle " << i;
    EXPECT_NEAR(R[6 * i + 1], expected(1, 1), 1e-12 * scale) << "particle " << i;
    EXPECT_NEAR(R[6 * i + 3], expected(0, 1), 1e-12 * scale) << "particle " << i;
    EXPECT_EQ(R[6 * i + 2], si[2] > 0 ? f * si[2] : 0.0) << "particle " << i;
    EXPECT_EQ(R[6 * i + 4], 0.0);
    EXPECT_EQ(R[6 * i + 5], 0.0);
  }
  EXPECT_GT(tensile, static_cast<int>(n / 2));
}

TEST(Soil, MomentumIsItsPairSumOnADisorderedState) {
  // The acceleration of every particle against the pair sum written out from its definition,
  // pair by pair over all particles within 2h (no neighbour list):
  //   a_i = sum_j m_j (sigma_i / rho_i^2 + sigma_j / rho_j^2 - Pi_ij I + f_ij^eta (R_i + R_j))
  //         . grad_i W_ij,
  // Pi_ij Monaghan's viscosity, f_ij = W_ij / W(dp), R the artificial stress of the particles
  // under tension. Positions moved by up to 0.3 dp, random stresses (some tensile, so R is
  // active on part of the block), velocities and densities: no term cancels by symmetry. The
  // sums differ only in the order of their terms: 1e-12 of the sum of their magnitudes.
  const Environment env = environment(2);
  const double alpha = 0.1, beta = 0.1, eta = 2.55;
  SoilModule soil(soil_parameters(with(elastic, {{"sph.soil.artificial_stress", "true"},
                                                 {"sph.soil.artificial_stress_eta", "2.55"},
                                                 {"sph.soil.alpha_pi", "0.1"},
                                                 {"sph.soil.beta_pi", "0.1"}})),
                  env);
  Block b = make_block(env, soil, 12);
  std::mt19937 rng(97u);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    for (int d = 0; d < 2; ++d) {
      b.ps.data(Field::position)[2 * i + d] += 0.3 * env.dp * u(rng);
      b.ps.data(Field::velocity)[2 * i + d] = 0.1 * u(rng);
    }
    b.ps.data(Field::density)[i] = soil.density() * (1 + 0.01 * u(rng));
    double* s = b.ps.data(Field::stress) + 6 * i;
    s[0] = -2e4 + 3e4 * u(rng);
    s[1] = -2e4 + 3e4 * u(rng);
    s[2] = -2e4;
    s[3] = 1e4 * u(rng);
  }
  b.search();
  soil.prepare(b.ps, b.neighbours);
  soil.interact(b.ps, b.neighbours);

  const WendlandC2<2> kernel(env.h);
  const double h = env.h, eta2 = 0.01 * h * h, w_dp = kernel.w(env.dp);
  const double alpha_c = alpha * soil.wave_speed();
  const std::size_t n = b.ps.n_active();
  const double* x = b.ps.data(Field::position);
  const double* v = b.ps.data(Field::velocity);
  const double* m = b.ps.data(Field::mass);
  const double* rho = b.ps.data(Field::density);
  const double* s = b.ps.data(Field::stress);
  const double* R = b.ps.data(Field::artificial_stress);
  auto has_r = [&](std::size_t i) {
    for (int c = 0; c < 6; ++c)
      if (R[6 * i + c] != 0) return true;
    return false;
  };
  std::size_t n_with_r = 0;
  for (std::size_t i = 0; i < n; ++i) {
    n_with_r += has_r(i);
    double a[2] = {0, 0}, scale = 0;
    for (std::size_t j = 0; j < n; ++j) {
      if (j == i) continue;
      const double dx[2] = {x[2 * i] - x[2 * j], x[2 * i + 1] - x[2 * j + 1]};
      const double r2 = dx[0] * dx[0] + dx[1] * dx[1];
      if (r2 >= 4 * h * h) continue;
      const double r = std::sqrt(r2), F = kernel.gradient_factor(r);
      const double vx = (v[2 * i] - v[2 * j]) * dx[0] + (v[2 * i + 1] - v[2 * j + 1]) * dx[1];
      const double mu = vx < 0 ? h * vx / (r2 + eta2) : 0.0;
      const double Pi = (-alpha_c * mu + beta * mu * mu) * 2 / (rho[i] + rho[j]);
      const double f_eta = has_r(i) || has_r(j) ? std::pow(kernel.w(r) / w_dp, eta) : 0.0;
      double T[6];
      for (int c = 0; c < 6; ++c)
        T[c] = s[6 * i + c] / (rho[i] * rho[i]) + s[6 * j + c] / (rho[j] * rho[j]) -
               (c < 3 ? Pi : 0.0) + f_eta * (R[6 * i + c] + R[6 * j + c]);
      const double f0 = m[j] * (T[0] * F * dx[0] + T[3] * F * dx[1]);
      const double f1 = m[j] * (T[3] * F * dx[0] + T[1] * F * dx[1]);
      a[0] += f0;
      a[1] += f1;
      scale += std::abs(f0) + std::abs(f1);
    }
    const double* ai = b.ps.data(Field::acceleration) + 2 * i;
    EXPECT_NEAR(ai[0], a[0], 1e-12 * scale) << i;
    EXPECT_NEAR(ai[1], a[1], 1e-12 * scale) << i;
  }
  EXPECT_GT(n_with_r, 10u);  // the artificial stress takes part
}

TEST(Soil, ElasticUpdateFollowsHookeAndRotatesObjectively) {
  // Uniform extension rate e in x (plane strain): d sigma_xx = M e dt, d sigma_yy =
  // d sigma_zz = lambda e dt, with M = K + 4G/3, lambda = K - 2G/3 (Hooke).
  const Environment env = environment(2);
  SoilModule soil(soil_parameters(with(elastic, {{"sph.soil.kernel_correction", "true"},
                                                 {"sph.soil.youngs_modulus", "1e7"},
                                                 {"sph.soil.poisson_ratio", "0.25"}})),
                  env);
  Block b = make_block(env, soil, 10);
  const double e = 0.5, dt = 1e-4;
  double* v = b.ps.data(Field::velocity);
  const double* x = b.ps.data(Field::position);
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    v[2 * i] = e * x[2 * i];
    v[2 * i + 1] = 0;
  }
  soil.configuration_rates(b.ps, b.neighbours);
  soil.update_configuration(b.ps, dt);
  const double E = 1e7, nu = 0.25;
  const double K = E / (3 * (1 - 2 * nu)), G = E / (2 * (1 + nu));
  const double* s = b.ps.data(Field::stress);
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    EXPECT_NEAR(s[6 * i + 0], (K + 4 * G / 3) * e * dt, 1e-8 * K * e * dt);
    EXPECT_NEAR(s[6 * i + 1], (K - 2 * G / 3) * e * dt, 1e-8 * K * e * dt);
    EXPECT_NEAR(s[6 * i + 2], (K - 2 * G / 3) * e * dt, 1e-8 * K * e * dt);
    EXPECT_NEAR(b.ps.data(Field::density)[i], soil.density() * (1 - e * dt), 1e-9 * soil.density());
  }
  // Rigid rotation v = w (-y, x): no strain, the stress only turns; its invariants stay.
  double* st = b.ps.data(Field::stress);
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    st[6 * i + 0] = -1e5, st[6 * i + 1] = -3e5, st[6 * i + 2] = -2e5, st[6 * i + 3] = 4e4;
    v[2 * i] = -2.0 * x[2 * i + 1];
    v[2 * i + 1] = 2.0 * x[2 * i];
  }
  soil.configuration_rates(b.ps, b.neighbours);
  for (int step = 0; step < 50; ++step) soil.update_configuration(b.ps, 1e-3);
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    const double* si = st + 6 * i;
    EXPECT_NEAR(si[0] + si[1], -4e5, 1e-6 * 4e5);
    EXPECT_NEAR(si[0] * si[1] - si[3] * si[3], 3e10 - 16e8, 1e-6 * 3e10);
    EXPECT_NEAR(si[2], -2e5, 1e-6 * 2e5);
  }
}

TEST(Soil, MuOfISoilShearsAtTheFrictionOfItsInertialNumber) {
  // A steady pure shear v = (e x, -e y) (gamma_dot = 2 e, no volume change) of a block at mean
  // pressure p0 with sph.soil.rheology = mu_i: each particle's stress must reach
  // sqrt(J2) = mu(I) p0, I = gamma_dot d / sqrt(p0 / rho_s), the law's steady state, so the
  // module hands its time step to the law. mu_s and mu_2: the plane-strain cones of 30 and 40 deg.
  const Environment env = environment(2);
  SoilModule soil(soil_parameters({{"sph.soil.model", "drucker_prager"},
                                   {"sph.soil.initial_stress", "zero"},
                                   {"sph.soil.artificial_stress", "false"},
                                   {"sph.soil.kernel_correction", "true"},
                                   {"sph.soil.friction_angle", "30"},
                                   {"sph.soil.rheology", "mu_i"},
                                   {"sph.soil.limiting_friction_angle", "40"},
                                   {"sph.soil.grain_diameter", "0.001"},
                                   {"sph.soil.grain_density", "2650"},
                                   {"sph.soil.inertial_number_i0", "0.3"}}),
                  env);
  Block b = make_block(env, soil, 10);
  const double p0 = 2e3, I = 0.1, gamma_dot = I * std::sqrt(p0 / 2650) / 0.001, dt = 1e-4;
  double* v = b.ps.data(Field::velocity);
  double* st = b.ps.data(Field::stress);
  const double* x = b.ps.data(Field::position);
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    v[2 * i] = 0.5 * gamma_dot * x[2 * i];
    v[2 * i + 1] = -0.5 * gamma_dot * x[2 * i + 1];
    for (int c = 0; c < 3; ++c) st[6 * i + c] = -p0;
  }
  soil.configuration_rates(b.ps, b.neighbours);
  for (int step = 0; step < 200; ++step) soil.update_configuration(b.ps, dt);
  auto cone = [](double deg) {
    const double t = std::tan(deg * M_PI / 180);
    return 3 * t / std::sqrt(9 + 12 * t * t);
  };
  const double mu = cone(30) + (cone(40) - cone(30)) * I / (0.3 + I);
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    const double* si = st + 6 * i;
    const double p = -(si[0] + si[1] + si[2]) / 3;
    const double sx = si[0] + p, sy = si[1] + p, sz = si[2] + p;
    const double j2 = 0.5 * (sx * sx + sy * sy + sz * sz) + si[3] * si[3];
    EXPECT_NEAR(p, p0, 1e-9 * p0);
    EXPECT_NEAR(std::sqrt(j2) / p, mu, 1e-9) << "particle " << i;
  }
}

TEST(Soil, UndrainedPorePressureFollowsTheVolumeAtThePoreFluidsBulkModulus) {
  // A saturated block (sigma' = -1e5 Pa, u = 5e4 Pa) compressed in x at the rate e (plane
  // strain, elastic skeleton): d eps_v = -e dt, so du = K_f e dt and the total stress
  // sigma' - u I changes by -(M + K_f) e dt in x and -(lambda + K_f) e dt in y and z, with
  // M = K + 4G/3, lambda = K - 2G/3; the P-wave speed takes K_f: sqrt((M + K_f) / rho).
  // An extension that would take u below 0 leaves it at 0: the pores take in air. A particle
  // with a suction (u < 0: unsaturated, its pores hold air) keeps it whatever its volume does.
  const Environment env = environment(2);
  const int n = 8;
  const double E = 1e7, nu = 0.25, K_f = 2e8, rho = 2000, s0 = -1e5, u0 = 5e4;
  const std::string file =
      (std::filesystem::temp_directory_path() / "soil_test_undrained.h5").string();
  {
    std::vector<double> stress, u;
    for (int i = 0; i < n * n; ++i) {
      const double si[6] = {s0, s0, s0, 0, 0, 0};
      stress.insert(stress.end(), si, si + 6);
      u.push_back(i == 0 ? -u0 : u0);  // particle 0: unsaturated
    }
    core::Hdf5Writer w(file);
    w.write("stress", stress);
    w.write("pore_pressure", u);
    w.close();
  }
  SoilModule soil(soil_parameters(with(elastic, {{"sph.soil.kernel_correction", "true"},
                                                 {"sph.soil.youngs_modulus", "1e7"},
                                                 {"sph.soil.poisson_ratio", "0.25"},
                                                 {"sph.soil.density", "2000"},
                                                 {"sph.soil.initial_stress", "file"},
                                                 {"sph.soil.initial_stress_file", file},
                                                 {"sph.soil.pore_pressure", "undrained"},
                                                 {"sph.soil.pore_fluid_bulk_modulus", "2e8"}})),
                  env);
  const double K = E / (3 * (1 - 2 * nu)), G = E / (2 * (1 + nu));
  const double M = K + 4 * G / 3, lambda = K - 2 * G / 3;
  EXPECT_NEAR(soil.wave_speed(), std::sqrt((M + K_f) / rho), 1e-12 * std::sqrt(K_f / rho));
  Block b = make_block(env, soil, n);
  soil.initialize(b.ps);
  const double e = 0.5, dt = 1e-4;
  double* v = b.ps.data(Field::velocity);
  const double* x = b.ps.data(Field::position);
  for (std::size_t i = 0; i < b.ps.size(); ++i) v[2 * i] = -e * x[2 * i], v[2 * i + 1] = 0;
  soil.configuration_rates(b.ps, b.neighbours);
  soil.update_configuration(b.ps, dt);
  const double* s = b.ps.data(Field::stress);
  const double* u = b.ps.data(Field::pore_pressure);
  const double scale = K_f * e * dt;
  const std::int32_t* id = b.ps.id();
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    if (id[i] == 0) {
      EXPECT_EQ(u[i], -u0);
      EXPECT_NEAR(s[6 * i + 0], s0 + u0 - M * e * dt, 1e-8 * scale);
      continue;
    }
    EXPECT_NEAR(u[i], u0 + K_f * e * dt, 1e-8 * scale);
    EXPECT_NEAR(s[6 * i + 0], s0 - u0 - (M + K_f) * e * dt, 1e-8 * scale);
    EXPECT_NEAR(s[6 * i + 1], s0 - u0 - (lambda + K_f) * e * dt, 1e-8 * scale);
    EXPECT_NEAR(s[6 * i + 2], s0 - u0 - (lambda + K_f) * e * dt, 1e-8 * scale);
  }
  // Extension by twice the strain that takes u back to 0 from where it is now.
  const double u1 = u0 + K_f * e * dt, t_open = 2 * u1 / (K_f * e);
  for (std::size_t i = 0; i < b.ps.size(); ++i) v[2 * i] = e * x[2 * i];
  soil.configuration_rates(b.ps, b.neighbours);
  soil.update_configuration(b.ps, t_open);
  for (std::size_t i = 0; i < b.ps.size(); ++i) EXPECT_EQ(u[i], id[i] == 0 ? -u0 : 0.0);
  std::filesystem::remove(file);
}

TEST(Soil, TimeStepIsTheCflOnThePWaveSpeed) {
  // The stiff soil of the issue: E = 1 GPa, nu = 0.3, rho = 2000: c_p = sqrt(M / rho).
  const Environment env = environment(2);
  SoilModule soil(soil_parameters(with(elastic, {{"sph.soil.youngs_modulus", "1e9"},
                                                 {"sph.soil.density", "2000"}})),
                  env);
  const double M = 1e9 * 0.7 / (1.3 * 0.4);
  EXPECT_NEAR(soil.wave_speed(), std::sqrt(M / 2000), 1e-12 * std::sqrt(M / 2000));
  Block b = make_block(env, soil, 6);
  soil.prepare(b.ps, b.neighbours);
  soil.interact(b.ps, b.neighbours);
  EXPECT_NEAR(soil.stable_time_step(b.ps), env.h / soil.wave_speed(), 1e-15);
  // A moving particle adds its speed: dt = h / (c_p + |v|).
  b.ps.data(Field::velocity)[0] = 3.0;
  EXPECT_NEAR(soil.stable_time_step(b.ps), env.h / (soil.wave_speed() + 3.0), 1e-15);
}

TEST(Soil, ReportNamesEveryStabilisationSwitch) {
  SoilModule soil(soil_parameters(with(elastic, {{"sph.soil.alpha_pi", "0.2"},
                                                 {"sph.soil.beta_pi", "0.1"},
                                                 {"sph.soil.kernel_correction", "true"},
                                                 {"sph.soil.local_damping", "0.3"},
                                                 {"sph.soil.viscous_damping", "5"}})),
                  environment(2));
  const auto r = soil.report();
  EXPECT_EQ(r.at("alpha_pi"), 0.2);
  EXPECT_EQ(r.at("beta_pi"), 0.1);
  EXPECT_EQ(r.at("artificial_stress"), false);
  EXPECT_EQ(r.at("artificial_stress_epsilon"), 0.5);
  EXPECT_EQ(r.at("artificial_stress_eta"), 2.55);
  EXPECT_EQ(r.at("kernel_correction"), true);
  EXPECT_EQ(r.at("local_damping xi_l"), 0.3);
  EXPECT_EQ(r.at("viscous_damping C_d [1/s]"), 5);
  EXPECT_EQ(r.at("wall_condition"), "no_slip");
  EXPECT_EQ(r.at("law").at("model"), "elastic");
}

TEST(Soil, ViscousDampingDecaysAFreeMotionExponentially) {
  // A free particle (no neighbours, no gravity) under a -= C_d v: the force is -C_d v exactly.
  const Environment env = environment(2);
  SoilModule soil(soil_parameters(with(elastic, {{"sph.soil.viscous_damping", "4"},
                                                 {"sph.soil.local_damping", "0.5"}})),
                  env);
  Block b = make_block(env, soil, 1);
  b.ps.data(Field::velocity)[0] = 2.0;
  soil.prepare(b.ps, b.neighbours);
  soil.interact(b.ps, b.neighbours);
  // Local damping: -xi_l |a + b| sign v with a + b = 0 here adds nothing.
  EXPECT_DOUBLE_EQ(b.ps.data(Field::acceleration)[0], -8.0);
  EXPECT_DOUBLE_EQ(b.ps.data(Field::acceleration)[1], 0.0);
}
