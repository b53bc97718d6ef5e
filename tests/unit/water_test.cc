// Weakly compressible water (sph/water.h) against closed forms and exact invariants: the Tait
// equation and its inverse, zero rates on a uniform lattice, the lattice-sum closed form of the
// continuity rate of a uniform expansion, momentum conservation of the pair forces, the Adami
// wall pressure of a hydrostatic column and the balance of gravity in its interior.
#include "sph/water.h"

#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <map>
#include <random>

#include "core/parameters.h"
#include "pipelines/scene.h"
#include "sph/cell_grid.h"
#include "sph/geometry.h"
#include "sph/neighbour_list.h"
#include "tests/unit/lattice_block.h"

using namespace geohazard;
using namespace geohazard::sph;

namespace {

/// Every sph.water.* key at its schema default, then the given values.
core::Parameters water_parameters(const std::map<std::string, std::string>& values) {
  return fixtures::module_parameters<WaterModule>(values, "water_test");
}

Environment environment(int dim, KernelType kernel, double dp = 0.01, double h_over_dp = 1.414) {
  Environment env;
  env.dim = dim;
  env.kernel = kernel;
  env.dp = dp;
  env.h = h_over_dp * dp;
  env.gravity = {0, 0, 0};
  env.gravity[dim - 1] = -9.81;
  env.reference_depth = 1;
  return env;
}

/// Sum over the offsets k != 0 of the infinite square lattice of spacing dp within the kernel
/// support of f(x_ij, r, F), with x_ij = k dp: the closed form of an SPH sum at an interior
/// particle.
template <class K>
double lattice_sum(const K& kernel, double dp,
                   const std::function<double(const double*, double, double)>& f) {
  constexpr int D = K::dimension;
  const int m = static_cast<int>(std::ceil(kernel.support() / dp));
  double s = 0;
  for (int kz = (D == 3 ? -m : 0); kz <= (D == 3 ? m : 0); ++kz)
    for (int ky = -m; ky <= m; ++ky)
      for (int kx = -m; kx <= m; ++kx) {
        if (kx == 0 && ky == 0 && kz == 0) continue;
        const double x[3] = {kx * dp, ky * dp, kz * dp};
        const double r = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
        if (r >= kernel.support()) continue;
        s += f(x, r, kernel.gradient_factor(r));
      }
  return s;
}

/// c = sum_j V_j (-F_ij) x_ij^2 on the lattice: the factor by which the SPH pressure gradient of a
/// linear field falls short of the exact gradient (1 for a perfect quadrature).
template <class K>
double gradient_consistency(const K& kernel, double dp) {
  const double V = std::pow(dp, K::dimension);
  return lattice_sum(kernel, dp,
                     [&](const double* x, double, double F) { return -V * F * x[0] * x[0]; });
}

double gradient_consistency(const Environment& env) {
  switch (env.kernel) {
    case KernelType::wendland_c2:
      return env.dim == 2 ? gradient_consistency(WendlandC2<2>(env.h), env.dp)
                          : gradient_consistency(WendlandC2<3>(env.h), env.dp);
    case KernelType::cubic_spline:
      return env.dim == 2 ? gradient_consistency(CubicSpline<2>(env.h), env.dp)
                          : gradient_consistency(CubicSpline<3>(env.h), env.dp);
  }
  return 0;
}

/// sum_j V_j |F_ij| r_ij on the lattice: the scale of the terms of a gradient sum [1/m].
double gradient_scale(const Environment& env) {
  const double V = std::pow(env.dp, env.dim);
  auto f = [&](const double*, double r, double F) { return V * std::abs(F) * r; };
  switch (env.kernel) {
    case KernelType::wendland_c2:
      return env.dim == 2 ? lattice_sum(WendlandC2<2>(env.h), env.dp, f)
                          : lattice_sum(WendlandC2<3>(env.h), env.dp, f);
    case KernelType::cubic_spline:
      return env.dim == 2 ? lattice_sum(CubicSpline<2>(env.h), env.dp, f)
                          : lattice_sum(CubicSpline<3>(env.h), env.dp, f);
  }
  return 0;
}

/// A block of n^dim fluid particles on the lattice x = (i + 1/2) dp at density rho, sorted into a
/// grid whose box is the block.
using Lattice = fixtures::LatticeBlock;

Lattice make_lattice(const Environment& env, const WaterModule& water, int n, double rho) {
  std::array<double, 3> upper{{0, 0, 0}};
  for (int d = 0; d < env.dim; ++d) upper[d] = n * env.dp;
  return fixtures::make_lattice_block(env, water.fields(), n,
                                     water.rest_density() * std::pow(env.dp, env.dim), rho,
                                     {{0, 0, 0}}, upper);
}

/// Lattice rows within the kernel support (offsets k with k dp < 2h): a particle at least this
/// many rows from every face has its full support inside the block; the others have it cut.
int support_layers(const Environment& env) {
  return static_cast<int>(std::ceil(2.0 * env.h / env.dp)) - 1;
}

struct Case {
  int dim;
  KernelType kernel;
  int n;  // particles per axis
};
const Case cases[] = {{2, KernelType::wendland_c2, 16},
                      {2, KernelType::cubic_spline, 16},
                      {3, KernelType::wendland_c2, 9},
                      {3, KernelType::cubic_spline, 9}};

std::string label(const Case& c) {
  return std::to_string(c.dim) + "D " +
         (c.kernel == KernelType::wendland_c2 ? "wendland_c2" : "cubic_spline");
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Equation of state

TEST(Water, TaitPressureAndDensityAreInverse) {
  for (const char* gamma : {"7", "3"}) {  // 7 takes the multiplication path, 3 std::pow
    for (const char* p0 : {"0", "1e5"}) {
      const core::Parameters prm = water_parameters({{"sph.water.sound_speed", "40"},
                                                     {"sph.water.tait_exponent", gamma},
                                                     {"sph.water.background_pressure", p0}});
      WaterModule w(prm, environment(2, KernelType::wendland_c2));
      const double rho0 = 1000, c0 = 40, g = std::stod(gamma), P0 = std::stod(p0);
      const double B = c0 * c0 * rho0 / g;
      // The rest state has exactly the background pressure: x^gamma - 1 is 0 for x = 1.
      EXPECT_EQ(w.pressure(rho0), P0);
      EXPECT_EQ(w.density(P0), rho0);
      for (double ratio : {0.95, 0.99, 0.999, 1.0001, 1.01, 1.05}) {
        const double rho = ratio * rho0;
        // Closed form; 1e-12 relative to B covers the cancellation in x^gamma - 1 (a few ulp of
        // x^gamma, i.e. ~1e-15 B, amplified by nothing worse).
        EXPECT_NEAR(w.pressure(rho), B * (std::pow(ratio, g) - 1) + P0, 1e-12 * B);
        EXPECT_NEAR(w.density(w.pressure(rho)), rho, 1e-12 * rho);
        const double p = P0 + (ratio - 1) * B;
        // Round trip in pressure: the absolute error is set by B (pressure differences are
        // formed at the scale B), so 1e-12 relative to max(|p|, B).
        EXPECT_NEAR(w.pressure(w.density(p)), p, 1e-12 * std::max(std::abs(p), B));
      }
    }
  }
}

TEST(Water, SoundSpeedAndTimeStepClosedForms) {
  const Environment env = environment(2, KernelType::wendland_c2);
  // sound_speed 0: c_0 = factor sqrt(g H), H the reference depth.
  const WaterModule automatic(water_parameters({{"sph.water.sound_speed_factor", "20"}}), env);
  EXPECT_NEAR(automatic.sound_speed(), 20 * std::sqrt(9.81 * 1.0), 1e-14 * 20 * std::sqrt(9.81));
  EXPECT_EQ(automatic.speed_limit(), automatic.sound_speed());
  // Before any interaction mu_max is 0 and dt = h / c0 exactly (one division).
  EXPECT_EQ(automatic.stable_time_step(ParticleSet(2)), env.h / automatic.sound_speed());
  // A viscous fluid is limited by 0.125 h^2 / nu when that is smaller.
  const WaterModule viscous(
      water_parameters({{"sph.water.sound_speed", "10"}, {"sph.water.viscosity", "0.01"}}), env);
  EXPECT_DOUBLE_EQ(viscous.stable_time_step(ParticleSet(2)),
                   std::min(env.h / 10, 0.125 * env.h * env.h / 0.01));

  const WaterModule free_slip(water_parameters({{"sph.water.wall_slip", "free_slip"}}), env);
  EXPECT_EQ(free_slip.fields(),
            (std::vector<Field>{Field::pressure, Field::acceleration, Field::density_rate}));
  EXPECT_EQ(automatic.fields().back(), Field::wall_velocity);  // no_slip is the default
}

TEST(Water, LatticeSumOfTheGradientConsistency) {
  // The figure quoted for Wendland C2 at h/dp = 1.414 in 2D. It is not a test of the module but
  // of the closed form the hydrostatic tests below rely on; 1e-4 is the quoted precision.
  EXPECT_NEAR(gradient_consistency(WendlandC2<2>(1.414), 1.0), 0.9922, 1e-4);
  // Isotropy of the lattice sum: the xx and yy sums agree and the xy sum vanishes (exact by the
  // lattice symmetries, up to round-off of ~1e-16 per term).
  WendlandC2<3> k(1.414);
  const double xx =
      lattice_sum(k, 1.0, [](const double* x, double, double F) { return -F * x[0] * x[0]; });
  const double zz =
      lattice_sum(k, 1.0, [](const double* x, double, double F) { return -F * x[2] * x[2]; });
  const double xy =
      lattice_sum(k, 1.0, [](const double* x, double, double F) { return -F * x[0] * x[1]; });
  EXPECT_NEAR(xx, zz, 1e-14 * xx);
  EXPECT_NEAR(xy, 0.0, 1e-14 * xx);
}

// ---------------------------------------------------------------------------------------------
// Uniform lattice

TEST(Water, UniformLatticeHasZeroRatesInTheInterior) {
  for (const Case& c : cases) {
    SCOPED_TRACE(label(c));
    const Environment env = environment(c.dim, c.kernel);
    // A background pressure makes the pressure term non-trivial: p = p0 everywhere.
    WaterModule w(water_parameters(
                      {{"sph.water.sound_speed", "30"}, {"sph.water.background_pressure", "1e5"}}),
                  env);
    Lattice l = make_lattice(env, w, c.n, w.rest_density());
    const int dim = c.dim;
    const double rho0 = w.rest_density();

    // Continuity with a rigid motion: translation plus rotation about z (2D and 3D). The pair
    // terms (v_i - v_j) . x_ij vanish exactly, only round-off of the velocities remains.
    double* v = l.ps.data(Field::velocity);
    const double* x = l.ps.data(Field::position);
    const double U[3] = {0.3, -0.2, 0.1}, omega = 0.7;
    double v_max = 0;
    for (std::size_t i = 0; i < l.ps.size(); ++i) {
      v[dim * i + 0] = U[0] - omega * x[dim * i + 1];
      v[dim * i + 1] = U[1] + omega * x[dim * i + 0];
      if (dim == 3) v[dim * i + 2] = U[2];
      double s = 0;
      for (int d = 0; d < dim; ++d) s += v[dim * i + d] * v[dim * i + d];
      v_max = std::max(v_max, std::sqrt(s));
    }
    w.configuration_rates(l.ps, l.neighbours);
    // Round-off: each of the ~30 (2D) to ~120 (3D) terms rho V |F| r |v| carries ~1e-16 relative
    // error, so 1e-12 of their sum is a margin of 100 over the worst case. Fourtakas diffusion is
    // on: with uniform density its hydrostatic correction is odd in x_ij and cancels in the
    // interior.
    const double scale = rho0 * 2 * v_max * gradient_scale(env);
    const int L = support_layers(env);
    std::size_t n_interior = 0;
    for (std::size_t i = 0; i < l.ps.size(); ++i) {
      if (!l.interior(i, L)) continue;
      ++n_interior;
      EXPECT_NEAR(l.ps.data(Field::density_rate)[i], 0.0, 1e-12 * scale) << i;
    }
    EXPECT_GT(n_interior, 0u);

    // Momentum at rest: every pressure is p0 and the pair forces cancel by symmetry.
    for (double& vi : l.ps.vector(Field::velocity)) vi = 0;
    w.prepare(l.ps, l.neighbours);
    for (std::size_t i = 0; i < l.ps.size(); ++i) ASSERT_EQ(l.ps.data(Field::pressure)[i], 1e5);
    w.interact(l.ps, l.neighbours);
    // Terms m_j 2 p0 / rho0^2 |F| r: same round-off argument as above.
    const double a_scale = 2 * 1e5 / rho0 * gradient_scale(env);
    const double* a = l.ps.data(Field::acceleration);
    for (std::size_t i = 0; i < l.ps.size(); ++i) {
      if (l.interior(i, L)) {
        for (int d = 0; d < dim; ++d) EXPECT_NEAR(a[dim * i + d], 0.0, 1e-12 * a_scale) << i;
      } else {
        // Truncated support at the block faces: the background pressure pushes outwards.
        double outward = 0;
        for (int d = 0; d < dim; ++d)
          outward += a[dim * i + d] * (x[dim * i + d] - 0.5 * c.n * env.dp);
        EXPECT_GT(outward, 0.0) << i;
      }
    }
  }
}

TEST(Water, ShearHasZeroAndExpansionTheLatticeContinuityRate) {
  for (const Case& c : cases) {
    SCOPED_TRACE(label(c));
    const Environment env = environment(c.dim, c.kernel);
    WaterModule w(water_parameters({{"sph.water.sound_speed", "30"}}), env);
    Lattice l = make_lattice(env, w, c.n, w.rest_density());
    const int dim = c.dim, L = support_layers(env);
    const double rho0 = w.rest_density(), rate = 0.5;  // [1/s]
    double* v = l.ps.data(Field::velocity);
    const double* x = l.ps.data(Field::position);
    const double v_max = rate * c.n * env.dp * dim;
    const double scale = rho0 * 2 * v_max * gradient_scale(env);  // as in the test above

    // Simple shear v_x = rate * y: div v = 0, and sum_j V_j y_ij x_ij F vanishes by the
    // reflection symmetry of the lattice.
    for (std::size_t i = 0; i < l.ps.size(); ++i) v[dim * i] = rate * x[dim * i + 1];
    w.configuration_rates(l.ps, l.neighbours);
    for (std::size_t i = 0; i < l.ps.size(); ++i)
      if (l.interior(i, L)) {
        EXPECT_NEAR(l.ps.data(Field::density_rate)[i], 0.0, 1e-12 * scale) << i;
      }

    // Uniform expansion v = rate x: drho/dt = rho sum_j V_j rate r_ij^2 F = -dim c rate rho with c
    // the lattice gradient consistency (the continuum value is -dim rate rho).
    for (std::size_t i = 0; i < l.ps.size(); ++i)
      for (int d = 0; d < dim; ++d) v[dim * i + d] = rate * x[dim * i + d];
    w.configuration_rates(l.ps, l.neighbours);
    const double expected = -dim * gradient_consistency(env) * rate * rho0;
    for (std::size_t i = 0; i < l.ps.size(); ++i)
      if (l.interior(i, L)) {
        EXPECT_NEAR(l.ps.data(Field::density_rate)[i], expected, 1e-12 * scale) << i;
      }
    // The lattice sum is a good quadrature at h/dp = 1.414: within 3 % of the continuum rate.
    EXPECT_NEAR(expected, -dim * rate * rho0, 0.03 * dim * rate * rho0);
  }
}

TEST(Water, PairForcesConserveMomentum) {
  // Random densities and velocities, every force term on (artificial viscosity with alpha and
  // beta, laminar viscosity): the pair forces are antisymmetric and the masses equal, so
  // sum_i m_i a_i = 0 for any state; with central forces only (no laminar term) the angular
  // momentum sum_i x_i x m_i a_i vanishes too.
  for (const char* nu : {"1e-3", "0"}) {
    for (const Case& c : cases) {
      SCOPED_TRACE(label(c) + ", nu = " + nu);
      const Environment env = environment(c.dim, c.kernel);
      WaterModule w(water_parameters({{"sph.water.sound_speed", "30"},
                                      {"sph.water.alpha_pi", "0.1"},
                                      {"sph.water.beta_pi", "0.2"},
                                      {"sph.water.viscosity", nu}}),
                    env);
      Lattice l = make_lattice(env, w, c.n, w.rest_density());
      const int dim = c.dim;
      std::mt19937 rng(1234u);
      std::uniform_real_distribution<double> u(-1, 1);
      for (double& r : l.ps.vector(Field::density)) r = w.rest_density() * (1 + 0.01 * u(rng));
      for (double& vi : l.ps.vector(Field::velocity)) vi = u(rng);
      w.prepare(l.ps, l.neighbours);
      w.interact(l.ps, l.neighbours);
      const double* a = l.ps.data(Field::acceleration);
      const double* m = l.ps.data(Field::mass);
      const double* x = l.ps.data(Field::position);
      double P[3] = {0, 0, 0}, abs_sum = 0, Lz = 0, abs_Lz = 0;
      for (std::size_t i = 0; i < l.ps.size(); ++i) {
        for (int d = 0; d < dim; ++d) {
          P[d] += m[i] * a[dim * i + d];
          abs_sum += m[i] * std::abs(a[dim * i + d]);
        }
        const double lz = m[i] * (x[dim * i] * a[dim * i + 1] - x[dim * i + 1] * a[dim * i]);
        Lz += lz;
        abs_Lz += std::abs(lz);
      }
      // Each pair force appears twice with opposite signs, summed in different orders: round-off
      // of ~1e-16 per term over ~1e3 particles x ~1e2 neighbours stays below 1e-12 of the sum
      // of |m a| (which itself is not small: the random state has large forces).
      ASSERT_GT(abs_sum, 0.0);
      for (int d = 0; d < dim; ++d) EXPECT_NEAR(P[d], 0.0, 1e-12 * abs_sum) << d;
      if (std::string(nu) == "0") {
        EXPECT_NEAR(Lz, 0.0, 1e-12 * abs_Lz);
      }
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Hydrostatic column (pipelines/scenes/hydrostatic.prm)

namespace {

struct Column {
  core::Parameters prm;
  Environment env;
  TankGeometry geometry;
  ParticleSet ps;
  CellGrid grid;
  NeighbourList neighbours;
  std::unique_ptr<WaterModule> water;
  double H;  // free-surface height [m]
};

/// The hydrostatic scene built the way the SPH stage builds it, up to the first force pass.
std::unique_ptr<Column> hydrostatic_column(const std::vector<std::string>& overrides) {
  auto c = std::make_unique<Column>();
  c->prm = core::read_scene(pipelines::scene_schema(),
                            std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/hydrostatic.prm",
                            overrides);
  const auto& prm = c->prm;
  c->env = read_environment(prm);
  Environment& env = c->env;
  c->geometry = read_geometry(prm, env.dim, env.dp, 2 * env.h);
  c->ps = ParticleSet(env.dim);
  c->ps.require(Field::pressure);
  env.reference_depth = fill_particles(c->geometry, env.dp, {prm.real("sph.water.density")},
                                       -env.gravity[env.dim - 1], c->ps);
  c->water = std::make_unique<WaterModule>(prm, env);
  for (Field f : c->water->fields()) c->ps.require(f);
  c->water->initialize(c->ps);
  c->grid.setup(env.dim, c->geometry.domain.lower, c->geometry.domain.upper, 2 * env.h);
  c->grid.sort(c->ps);
  c->neighbours.build(c->ps, c->grid, 2 * env.h);
  c->water->prepare(c->ps, c->neighbours);
  c->water->interact(c->ps, c->neighbours);
  c->water->configuration_rates(c->ps, c->neighbours);
  c->H = c->geometry.fluid.front().upper[env.dim - 1];
  return c;
}

}  // namespace

TEST(Water, WallPressureIsTheHydrostaticExtrapolation) {
  // Adami et al. 2012, eq. 27: p_w = sum_f (p_f + rho_f g . (x_w - x_f)) W / sum_f W. For the
  // hydrostatic p_f = rho0 g (H - y_f) and rho_f = rho0 this is rho0 g (H - y_w) exactly. A stiff
  // fluid (c0 = 1e4 m/s) makes rho_f = rho0 (1 + O(g H / c0^2 = 1e-7)), so 1e-6 rho0 g H bounds
  // the difference; walls with no fluid in reach keep the background pressure 0.
  const auto c = hydrostatic_column({"sph.water.sound_speed=1e4"});
  const int dim = c->env.dim;
  const double rho0 = c->water->rest_density(), g = 9.81;
  std::size_t n_checked = 0;
  for (std::size_t i = 0; i < c->ps.n_active(); ++i) {
    if (c->ps.kind()[i] != Kind::wall) continue;
    const double* x = c->ps.data(Field::position) + dim * i;
    // Does a fluid particle lie within the support? (brute force)
    bool reached = false;
    for (std::size_t j = 0; j < c->ps.n_active() && !reached; ++j) {
      if (c->ps.kind()[j] != Kind::fluid) continue;
      double r2 = 0;
      for (int d = 0; d < dim; ++d) {
        const double dx = x[d] - c->ps.data(Field::position)[dim * j + d];
        r2 += dx * dx;
      }
      reached = r2 < 4 * c->env.h * c->env.h;
    }
    const double p = c->ps.data(Field::pressure)[i];
    if (!reached) {
      EXPECT_EQ(p, 0.0);
      continue;
    }
    ++n_checked;
    EXPECT_NEAR(p, rho0 * g * (c->H - x[dim - 1]), 1e-6 * rho0 * g * c->H) << i;
    EXPECT_EQ(c->ps.data(Field::density)[i], c->water->density(p));
  }
  EXPECT_GT(n_checked, 100u);
}

TEST(Water, PairSumsAreTheirDefinitionsOnADisorderedState) {
  // The continuity and momentum rates of every fluid particle against the pair sums written out
  // from their definitions, pair by pair over all particles within 2h (no neighbour list):
  //   drho_i = rho_i sum_j V_j F_ij v_ij . x_ij
  //            - 2 delta h c0 sum_(j fluid) (rho_j - rho_i + rho0 g . x_ij / c0^2) V_j F_ij,
  //   a_i = sum_j m_j [nu_ij v_ij - ((p_i + p_j) / (rho_i rho_j) + Pi_ij) x_ij] F_ij,
  // Pi_ij Monaghan's viscosity (alpha and beta), nu_ij the Lo & Shao laminar term, the wall
  // velocity the mirrored one (no slip) or none (free slip). The state is disordered (positions
  // moved by up to 0.3 dp, random velocities and densities) so that no term cancels by symmetry.
  // The sums differ only in the order of their terms: 1e-12 of the sum of the terms' magnitudes.
  for (const char* slip : {"no_slip", "free_slip"}) {
    SCOPED_TRACE(slip);
    const double alpha = 0.1, beta = 0.2, nu = 1e-3, delta = 0.1, c0 = 30;
    auto c = hydrostatic_column({std::string("sph.water.wall_slip=") + slip,
                                 "sph.water.sound_speed=30", "sph.water.alpha_pi=0.1",
                                 "sph.water.beta_pi=0.2", "sph.water.viscosity=1e-3",
                                 "sph.water.delta=0.1",
                                 "sph.water.density_diffusion=fourtakas"});
    const int dim = c->env.dim;
    ASSERT_EQ(dim, 2);
    ParticleSet& ps = c->ps;
    const double rho0 = c->water->rest_density(), h = c->env.h, dp = c->env.dp;
    std::mt19937 rng(4321u);
    std::uniform_real_distribution<double> u(-1, 1);
    for (std::size_t i = 0; i < ps.n_active(); ++i) {
      if (ps.kind()[i] != Kind::fluid) continue;
      for (int d = 0; d < dim; ++d) {
        ps.data(Field::position)[dim * i + d] += 0.3 * dp * u(rng);
        ps.data(Field::velocity)[dim * i + d] = u(rng);
      }
      ps.data(Field::density)[i] = rho0 * (1 + 0.01 * u(rng));
    }
    c->grid.sort(ps);
    c->neighbours.build(ps, c->grid, 2 * h);
    c->water->prepare(ps, c->neighbours);
    c->water->interact(ps, c->neighbours);
    c->water->configuration_rates(ps, c->neighbours);

    const WendlandC2<2> kernel(h);
    const bool no_slip = std::string(slip) == "no_slip";
    const std::size_t n = ps.n_active();
    const double* x = ps.data(Field::position);
    const double* v = ps.data(Field::velocity);
    const double* m = ps.data(Field::mass);
    const double* rho = ps.data(Field::density);
    const double* p = ps.data(Field::pressure);
    const double* vw = no_slip ? ps.data(Field::wall_velocity) : nullptr;
    const double g[2] = {c->env.gravity[0], c->env.gravity[1]};
    std::size_t n_checked = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (ps.kind()[i] != Kind::fluid) continue;
      double div = 0, diff = 0, a[2] = {0, 0}, scale_drho = 0, scale_a = 0;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == i || ps.kind()[j] == Kind::removed) continue;
        const double dx[2] = {x[2 * i] - x[2 * j], x[2 * i + 1] - x[2 * j + 1]};
        const double r2 = dx[0] * dx[0] + dx[1] * dx[1];
        if (r2 >= 4 * h * h) continue;
        const bool fluid_j = ps.kind()[j] == Kind::fluid;
        const double F = kernel.gradient_factor(std::sqrt(r2));
        const double VF = m[j] / rho[j] * F;
        // Continuity: walls are at rest.
        const double vj[2] = {fluid_j ? v[2 * j] : 0.0, fluid_j ? v[2 * j + 1] : 0.0};
        const double t_div = ((v[2 * i] - vj[0]) * dx[0] + (v[2 * i + 1] - vj[1]) * dx[1]) * VF;
        div += t_div;
        double t_diff = 0;
        if (fluid_j)
          t_diff = -(rho[j] - rho[i] + rho0 / (c0 * c0) * (g[0] * dx[0] + g[1] * dx[1])) * VF;
        diff += t_diff;
        scale_drho += std::abs(rho[i] * t_div) + std::abs(2 * delta * h * c0 * t_diff);
        // Momentum.
        const bool viscous = fluid_j || no_slip;
        double uj[2] = {vj[0], vj[1]};
        if (!fluid_j && no_slip) uj[0] = vw[2 * j], uj[1] = vw[2 * j + 1];
        const double dv[2] = {v[2 * i] - uj[0], v[2 * i + 1] - uj[1]};
        const double vx = dv[0] * dx[0] + dv[1] * dx[1];
        const double mu = viscous && vx < 0 ? h * vx / (r2 + 0.01 * h * h) : 0.0;
        const double Pi = (-alpha * c0 * mu + beta * mu * mu) * 2 / (rho[i] + rho[j]);
        const double s = m[j] * ((p[i] + p[j]) / (rho[i] * rho[j]) + Pi) * F;
        const double lam =
            viscous ? m[j] * 4 * nu * F * r2 / (r2 + 0.01 * h * h) / (rho[i] + rho[j]) : 0.0;
        for (int d = 0; d < 2; ++d) {
          a[d] += lam * dv[d] - s * dx[d];
          scale_a += std::abs(lam * dv[d]) + std::abs(s * dx[d]);
        }
      }
      const double drho = rho[i] * div + 2 * delta * h * c0 * diff;
      EXPECT_NEAR(ps.data(Field::density_rate)[i], drho, 1e-12 * scale_drho) << i;
      for (int d = 0; d < 2; ++d)
        EXPECT_NEAR(ps.data(Field::acceleration)[2 * i + d], a[d], 1e-12 * scale_a) << i << " " << d;
      ++n_checked;
    }
    EXPECT_GT(n_checked, 100u);
  }
}

TEST(Water, StiffHydrostaticColumnFeelsTheLatticeGradient) {
  // With p linear in depth, uniform density and a full lattice (fluid plus walls), the momentum
  // sum is exactly (V/rho) sum_j F x_ij x_ij^T grad p = c g upwards: c = 0.9922 is the lattice
  // gradient consistency. c0 = 1e4 m/s leaves a density variation of g H / c0^2 = 1e-7, whose
  // effect on the acceleration (terms 2 p_i / (rho_i rho_j), about 2 g H / c0^2 relative) stays
  // below 1e-6; 1e-5 relative is the tolerance. Interior: depth >= support (the free surface
  // truncates the kernel above that); the walls complete the lattice at the sides and bottom.
  const auto c = hydrostatic_column({"sph.water.sound_speed=1e4"});
  const int dim = c->env.dim;
  const double g = 9.81, cl = gradient_consistency(c->env);
  std::size_t n_checked = 0;
  for (std::size_t i = 0; i < c->ps.n_active(); ++i) {
    if (c->ps.kind()[i] != Kind::fluid) continue;
    const double* x = c->ps.data(Field::position) + dim * i;
    if (c->H - x[dim - 1] < 2 * c->env.h) continue;
    ++n_checked;
    const double* a = c->ps.data(Field::acceleration) + dim * i;
    EXPECT_NEAR(a[dim - 1], cl * g, 1e-5 * g) << "at x = " << x[0] << ", y = " << x[1];
    for (int d = 0; d + 1 < dim; ++d) EXPECT_NEAR(a[d], 0.0, 1e-5 * g) << i;
  }
  EXPECT_GT(n_checked, 200u);
}

TEST(Water, HydrostaticSceneBalancesGravityInTheInterior) {
  // The scene as written (c0 = 20 sqrt(g H)). To first order in g d / c0^2 the momentum sum with
  // p linear in depth d and rho = rho0 (1 + g d / c0^2) is
  //   a_y = c g (rho0 / rho)^2 (1 - 2 p / (rho c0^2)) = c g (1 - 4 g d / c0^2),
  // c the lattice gradient consistency (0.9922 for Wendland C2 at h/dp = 1.414). So the
  // interaction (without the body force, which the stage adds) holds the column up to within
  // 1 - c = 0.78 % plus 4 g H / c0^2 = 4 / 20^2 = 1 % at the bottom: 2 % is the tolerance for every
  // particle a kernel support below the free surface, next to the walls too.
  const auto c = hydrostatic_column({});
  const int dim = c->env.dim;
  const double g = 9.81, cl = gradient_consistency(c->env), c0 = c->water->sound_speed();
  const double support = 2 * c->env.h;
  const Box& tank = c->geometry.tank;
  std::size_t n_checked = 0, n_away = 0;
  double worst = 0;
  for (std::size_t i = 0; i < c->ps.n_active(); ++i) {
    if (c->ps.kind()[i] != Kind::fluid) continue;
    const double* x = c->ps.data(Field::position) + dim * i;
    const double depth = c->H - x[dim - 1];
    if (depth < support) continue;
    ++n_checked;
    const double* a = c->ps.data(Field::acceleration) + dim * i;
    double e2 = (a[dim - 1] - g) * (a[dim - 1] - g);
    for (int d = 0; d + 1 < dim; ++d) e2 += a[d] * a[d];
    worst = std::max(worst, std::sqrt(e2) / g);

    // A support away from the walls too, the first-order form holds up to the second-order terms
    // O((gamma g d / c0^2)^2) <= (7 / 400)^2 = 3e-4; the horizontal part vanishes by the mirror
    // symmetry of the lattice up to round-off (terms of ~p/rho |F| r ~ 1e3 m/s2, 1e-12 of g is
    // ample for ~30 terms of 1e-16 relative error).
    double to_wall = x[dim - 1] - tank.lower[dim - 1];
    for (int d = 0; d + 1 < dim; ++d)
      to_wall = std::min({to_wall, x[d] - tank.lower[d], tank.upper[d] - x[d]});
    if (to_wall < support) continue;
    ++n_away;
    EXPECT_NEAR(a[dim - 1] / g, cl * (1 - 4 * g * depth / (c0 * c0)), 3e-4) << "depth " << depth;
    for (int d = 0; d + 1 < dim; ++d) EXPECT_NEAR(a[d], 0.0, 1e-12 * g) << "depth " << depth;
  }
  EXPECT_GT(n_checked, 200u);
  EXPECT_GT(n_away, 100u);
  EXPECT_LT(worst, 0.02);
}

TEST(Water, FourtakasDiffusionRemovesTheHydrostaticPart) {
  // At rest only the density diffusion contributes to drho/dt. Molteni & Colagrossi's term sees
  // the hydrostatic density gradient wherever the support is cut (free surface, walls, which take
  // no part in the diffusion sum); Fourtakas et al. subtract the linearised hydrostatic density,
  // leaving only the Tait non-linearity, a fraction 1 - (1 + p/B)^(1/gamma - 1) ~ (1 - 1/gamma)
  // p/B <= 1.5 % of the Molteni term (p/B = gamma g H / c0^2 = 7 / 400 at the bottom). 2 % is the
  // tolerance.
  const auto fourtakas = hydrostatic_column({"sph.water.density_diffusion=fourtakas"});
  const auto molteni = hydrostatic_column({"sph.water.density_diffusion=molteni"});
  double max_f = 0, max_m = 0;
  for (std::size_t i = 0; i < fourtakas->ps.n_active(); ++i)
    if (fourtakas->ps.kind()[i] == Kind::fluid)
      max_f = std::max(max_f, std::abs(fourtakas->ps.data(Field::density_rate)[i]));
  for (std::size_t i = 0; i < molteni->ps.n_active(); ++i)
    if (molteni->ps.kind()[i] == Kind::fluid)
      max_m = std::max(max_m, std::abs(molteni->ps.data(Field::density_rate)[i]));
  ASSERT_GT(max_m, 0.0);
  EXPECT_LT(max_f, 0.02 * max_m) << "fourtakas " << max_f << ", molteni " << max_m;
}
