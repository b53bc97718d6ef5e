// The SPH soil module's pore water (sph/soil_pore_flow.cc, sph/soil_initial_state.cc) against
// exact properties: Brookshaw's Laplacian of the piezometric pressure, the drained free surface,
// the flow's sub-steps, the surface load, the water table of the K0 state, and the rule that
// only saturated pores carry the flow.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "core/hdf5_file.h"
#include "sph/anisotropic_darcy.h"
#include "sph/kernels.h"
#include "sph/soil.h"
#include "tests/unit/soil_test_support.h"
#include "tests/unit/test_support.h"

using namespace geohazard;
using namespace geohazard::sph;
using namespace geohazard::sph::soil_test;

namespace {
/// A soil block of n x n particles (2D, dp = 0.01 m, g = 9.81 m/s2 down) with the effective
/// stress -1e5 Pa and the pore pressure u(x, y) of a particle file, pore_pressure =
/// consolidating at K_f = 1e8 Pa and rho_w = 1000 kg/m3; every face of the block is free.
struct FlowBlock {
  Environment env;
  std::unique_ptr<SoilModule> soil;
  std::unique_ptr<Block> block;
};

FlowBlock flow_block(int n, const std::function<double(double, double)>& u_of,
                     const std::map<std::string, std::string>& keys, const std::string& name) {
  FlowBlock f;
  f.env = environment(2);
  f.env.gravity = {0, -9.81, 0};
  const std::string file =
      (std::filesystem::temp_directory_path() / ("soil_test_" + name + ".h5")).string();
  {
    std::vector<double> stress, u;
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double si[6] = {-1e5, -1e5, -1e5, 0, 0, 0};
        stress.insert(stress.end(), si, si + 6);
        u.push_back(u_of((i + 0.5) * f.env.dp, (j + 0.5) * f.env.dp));
      }
    core::Hdf5Writer w(file);
    w.write("stress", stress);
    w.write("pore_pressure", u);
    w.close();
  }
  f.soil = std::make_unique<SoilModule>(
      soil_parameters(with(with(elastic, {{"sph.soil.initial_stress", "file"},
                                          {"sph.soil.initial_stress_file", file},
                                          {"sph.soil.pore_pressure", "consolidating"},
                                          {"sph.soil.pore_fluid_bulk_modulus", "1e8"},
                                          {"sph.soil.pore_fluid_density", "1000"}}),
                           keys)),
      f.env);
  f.block = std::make_unique<Block>(make_block(f.env, *f.soil, n));
  f.soil->initialize(f.block->ps);
  std::filesystem::remove(file);
  return f;
}

/// v as a scene value (std::to_string keeps six decimals only).
std::string decimal(double v) {
  std::ostringstream o;
  o.precision(17);
  o << v;
  return o.str();
}

/// du/dt of the flow alone over one short step of a block at rest [Pa/s].
std::vector<double> flow_rate(FlowBlock& f, double dt) {
  const std::vector<double> before(f.block->ps.data(Field::pore_pressure),
                                   f.block->ps.data(Field::pore_pressure) + f.block->ps.size());
  f.soil->configuration_rates(f.block->ps, f.block->neighbours);
  f.soil->update_configuration(f.block->ps, dt);
  std::vector<double> rate(before.size());
  for (std::size_t i = 0; i < rate.size(); ++i)
    rate[i] = (f.block->ps.data(Field::pore_pressure)[i] - before[i]) / dt;
  return rate;
}
}  // namespace

TEST(Soil, ConsolidatingFlowIsBrookshawsLaplacianOfThePiezometricPressure) {
  // phi = u - rho_w g . x = u + rho_w g y. With u hydrostatic below the block's top plus c x^2,
  // phi = const + c x^2: inside (three layers from every face: the full support of 2h) the
  // rate is K_f k / gamma_w 2 c, the hydrostatic part giving no flow; a linear phi gives none
  // at all. The sum is symmetric, so the mean of the quadratic's x_ij terms cancels; the flow
  // divides it by the lattice sum lambda = sum_j V_j (-F_ij) x_ij^2 r^2 / (r^2 + eta^2) (the
  // continuum's 1), which lies more than 1 % below 1 here.
  const int n = 16;
  const double dp = 0.01, top = n * dp, gamma_w = 1000 * 9.81, K_f = 1e8, k = 1e-6, c = 1e6;
  const std::map<std::string, std::string> keys = {{"sph.soil.hydraulic_conductivity", "1e-6"}};
  FlowBlock quad = flow_block(
      n, [&](double x, double y) { return gamma_w * (top - y) + c * (x - 0.08) * (x - 0.08); },
      keys, "flow_quadratic");
  const std::vector<double> rate = flow_rate(quad, 1e-7);
  const WendlandC2<2> kernel(quad.env.h);
  const double eta2 = 0.01 * quad.env.h * quad.env.h;
  double lambda = 0;
  for (int a = -4; a <= 4; ++a)
    for (int b = -4; b <= 4; ++b) {
      const double r2 = (a * a + b * b) * dp * dp;
      if (r2 > 0) lambda -= dp * dp * kernel.gradient_factor(std::sqrt(r2)) * a * a * dp * dp * r2 / (r2 + eta2);
    }
  EXPECT_NEAR(lambda, 1.0, 0.03);
  EXPECT_GT(std::abs(lambda - 1.0), 0.01);
  const double expected = K_f * k / gamma_w * 2 * c;
  int inside = 0;
  for (std::size_t i = 0; i < quad.block->ps.size(); ++i) {
    if (!quad.block->interior(i, 3)) continue;
    EXPECT_NEAR(rate[i], expected, 1e-6 * expected) << i;
    ++inside;
  }
  EXPECT_EQ(inside, (n - 6) * (n - 6));
  FlowBlock linear = flow_block(
      n, [&](double x, double y) { return gamma_w * (top - y) + 3e5 * x; }, keys, "flow_linear");
  const std::vector<double> none = flow_rate(linear, 1e-7);
  for (std::size_t i = 0; i < linear.block->ps.size(); ++i)
    if (linear.block->interior(i, 3)) {
      EXPECT_NEAR(none[i], 0.0, 1e-6 * expected) << i;
    }
}

TEST(Soil, AnisotropicFlowIsTheTensorLaplacianOnTheLattice) {
  // k_v = a k_h (sph/anisotropic_darcy.h): with phi = const + c_x x^2 + c_y y^2 the rate inside
  // is K_f / gamma_w 2 (c_x k_h + c_y k_v), exact on the lattice up to the weight table's
  // interpolation (1e-4), for a strongly and a mildly layered soil and one more conductive
  // along gravity; a mixed phi = c x y gives no flow (K holds no xy part).
  const int n = 16;
  const double dp = 0.01, top = n * dp, gamma_w = 1000 * 9.81, K_f = 1e8, k = 1e-6;
  const double cx = 1e6, cy = 4e5;
  for (const double a : {0.1, 0.5, 3.0}) {
    const std::map<std::string, std::string> keys = {
        {"sph.soil.hydraulic_conductivity", "1e-6"},
        {"sph.soil.vertical_hydraulic_conductivity", decimal(a * k)}};
    FlowBlock quad = flow_block(
        n,
        [&](double x, double y) {
          return gamma_w * (top - y) + cx * (x - 0.08) * (x - 0.08) + cy * (y - 0.08) * (y - 0.08);
        },
        keys, "flow_anisotropic");
    const std::vector<double> rate = flow_rate(quad, 1e-7);
    const double expected = K_f / gamma_w * 2 * (cx * k + cy * a * k);
    int inside = 0;
    for (std::size_t i = 0; i < quad.block->ps.size(); ++i) {
      if (!quad.block->interior(i, 3)) continue;
      EXPECT_NEAR(rate[i], expected, 1e-4 * expected) << "a = " << a << ", particle " << i;
      ++inside;
    }
    EXPECT_EQ(inside, (n - 6) * (n - 6));
    FlowBlock mixed = flow_block(
        n,
        [&](double x, double y) {
          return 1e4 + gamma_w * (top - y) + cx * (x - 0.08) * (y - 0.08);  // u > 0: saturated
        },
        keys, "flow_anisotropic_mixed");
    const std::vector<double> none = flow_rate(mixed, 1e-7);
    for (std::size_t i = 0; i < mixed.block->ps.size(); ++i)
      if (mixed.block->interior(i, 3)) {
        EXPECT_NEAR(none[i], 0.0, 1e-6 * expected) << "a = " << a << ", particle " << i;
      }
  }
}

TEST(Soil, AnisotropicPairWeightsArePositiveAndIsotropicAtOne) {
  // The weight must be positive for every k_v / k_h and direction (a negative pair weight lets
  // a mode grow in the explicit sub-steps; Espanol & Revenga's is negative along gravity for
  // k_h / k_v > 3), and exactly Brookshaw's at a = 1.
  const Environment env = environment(2);
  AnisotropicWeight weight;
  const WendlandC2<2> kernel(env.h);
  weight.calibrate(kernel, env.dp, 0.01 * env.h * env.h);
  int negative = 0;
  for (const double a : {0.01, 0.03, 0.1, 0.3, 1.0, 3.0, 10.0, 100.0})
    for (int s = 0; s <= 20; ++s) {
      const double c2 = s / 20.0;
      EXPECT_GT(weight(a, c2, 2), 0.0) << a << " " << c2;
      const double espanol_revenga = 1.0 + 0.5 * (a - 1) * (4 * c2 - 1);
      negative += espanol_revenga < 0 ? 1 : 0;
    }
  // It is negative where (4 c^2 - 1) (1 - a) > 2: along gravity for a < 1/3 (c^2 >= 0.8 for
  // a = 0.01 and 0.03, >= 0.85 for a = 0.1, c^2 = 1 for a = 0.3: 5 + 5 + 4 + 1 of the
  // directions sampled), across it for a > 3 (c^2 <= 0.15 for a = 10, <= 0.2 for a = 100:
  // 4 + 5), never for 1/3 <= a <= 3.
  EXPECT_EQ(negative, 24);
  for (int s = 0; s <= 10; ++s) EXPECT_NEAR(weight(1.0, s / 10.0, 2), 1.0, 1e-12);
  // The weight's continuum moments are those of K (no lattice): the angular mean of m (1 - c^2)
  // and m c^2 over the circle is 1/2 and a/2.
  for (const double a : {0.1, 0.5, 4.0}) {
    double across = 0, along = 0;
    const int steps = 20000;
    for (int s = 0; s < steps; ++s) {
      const double t = 2 * M_PI * (s + 0.5) / steps, c2 = std::sin(t) * std::sin(t);
      across += AnisotropicWeight::continuum(a, c2, 2) * (1 - c2) / steps;
      along += AnisotropicWeight::continuum(a, c2, 2) * c2 / steps;
    }
    EXPECT_NEAR(across, 0.5, 1e-9) << a;
    EXPECT_NEAR(along, 0.5 * a, 1e-9) << a;
  }
}

TEST(Soil, AnisotropicFlowOnADisorderedArrangementErrsAsTheIsotropicOne) {
  // Particles moved off the lattice by up to 0.05 dp (a body that has settled): Brookshaw's
  // sum is then no longer exact (its error is of zeroth order in the disorder: the rates of a
  // quadratic phi scatter by 9 % rms about the tensor Laplacian's, isotropic or not). The
  // anisotropic weight must not make it much worse: for a = 1/2 its mean stays within 1 % of
  // the isotropic sum's and its scatter within 1.25 times; for a = 1/10, 3 % and 2 times
  // (docs/design.md has the figures up to 0.25 dp).
  const int n = 20;
  const double dp = 0.01, top = n * dp, gamma_w = 1000 * 9.81, K_f = 1e8, k = 1e-6;
  const double cx = 1e6, cy = 1e6;
  double iso_mean = 0, iso_rms = 0;
  for (const double a : {1.0, 0.5, 0.1}) {
    const std::map<std::string, std::string> keys = {
        {"sph.soil.hydraulic_conductivity", "1e-6"},
        {"sph.soil.vertical_hydraulic_conductivity", decimal(a * k)},
        {"sph.soil.drained_surface", "false"}};  // the Laplacian alone
    auto phi = [&](double x, double y) {
      return gamma_w * (top - y) + cx * (x - 0.1) * (x - 0.1) + cy * (y - 0.1) * (y - 0.1);
    };
    FlowBlock f = flow_block(n, phi, keys, "flow_disordered");
    double* x = f.block->ps.data(Field::position);
    double* u = f.block->ps.data(Field::pore_pressure);
    std::uint64_t state = 12345;
    auto jitter = [&]() {  // uniform in [-0.05, 0.05] dp, the same sequence for every a
      state = state * 6364136223846793005ull + 1442695040888963407ull;
      return (static_cast<double>(state >> 11) / 9007199254740992.0 - 0.5) * 0.1 * dp;
    };
    for (std::size_t i = 0; i < f.block->ps.size(); ++i) {
      x[2 * i] += jitter();
      x[2 * i + 1] += jitter();
      u[i] = phi(x[2 * i], x[2 * i + 1]);
    }
    f.block->search();
    const std::vector<double> rate = flow_rate(f, 1e-7);
    const double expected = K_f / gamma_w * 2 * (cx * k + cy * a * k);
    double mean = 0, square = 0;
    int inside = 0;
    for (std::size_t i = 0; i < f.block->ps.size(); ++i) {
      if (!f.block->interior(i, 4)) continue;
      mean += rate[i] / expected;
      square += (rate[i] / expected - 1) * (rate[i] / expected - 1);
      ++inside;
    }
    mean /= inside;
    const double rms = std::sqrt(square / inside);
    if (a == 1.0) {
      iso_mean = mean;
      iso_rms = rms;
      EXPECT_NEAR(mean, 1.0, 0.02);
      EXPECT_LT(rms, 0.15);
      continue;
    }
    EXPECT_NEAR(mean, iso_mean, a >= 0.5 ? 0.01 : 0.03) << "a = " << a;
    EXPECT_LT(rms, (a >= 0.5 ? 1.25 : 2.0) * iso_rms) << "a = " << a;
  }
}

TEST(Soil, ADrainedFreeSurfaceHoldsTheWaterTableAndDrainsAnExcess) {
  // The free surface drains at u = 0: with the water table at the block's top the top row
  // (away from the block's sides) stays hydrostatic, to round-off of the flow's scale
  // K_f k / dp; the free sides and bottom, where u > 0, drain (du/dt < 0). An excess pore
  // pressure drains through the top and nowhere inside.
  const int n = 16;
  const double dp = 0.01, top = n * dp, gamma_w = 1000 * 9.81, K_f = 1e8, k = 1e-6;
  const std::map<std::string, std::string> keys = {{"sph.soil.hydraulic_conductivity", "1e-6"}};
  const double scale = K_f * k / dp;
  for (const double excess : {0.0, 1e4}) {
    FlowBlock f = flow_block(
        n, [&](double, double y) { return gamma_w * (top - y) + excess; }, keys,
        "drained_surface");
    const std::vector<double> rate = flow_rate(f, 1e-7);
    const double* x = f.block->ps.data(Field::position);
    for (std::size_t i = 0; i < f.block->ps.size(); ++i) {
      const long col = std::lround(x[2 * i] / dp - 0.5), row = std::lround(x[2 * i + 1] / dp - 0.5);
      const bool away_from_sides = col >= 3 && col < n - 3;
      if (row == n - 1 && away_from_sides) {
        if (excess == 0)
          EXPECT_NEAR(rate[i], 0.0, 1e-9 * scale) << i;
        else
          EXPECT_LT(rate[i], -0.1 * scale) << i;
      }
      if (col == 0 || col == n - 1 || row == 0) {
        EXPECT_LT(rate[i], 0.0) << i;
      }
      if (f.block->interior(i, 3)) {
        EXPECT_NEAR(rate[i], 0.0, 1e-9 * scale) << i;
      }
    }
  }
}

TEST(Soil, ConsolidatingFlowSubStepsAsItsStabilityNeedsAndStaysMonotone) {
  // k = 1e-2 m/s at K_f = 1e8: a step of 1e-4 s is far beyond the flow's explicit limit, so the
  // flow takes sub-steps (run.json counts them), and the drained excess stays between 0 and
  // its initial value (no overshoot).
  const double u0 = 1e4;
  FlowBlock f = flow_block(
      12, [&](double, double) { return u0; },
      {{"sph.soil.hydraulic_conductivity", "1e-2"}}, "flow_substeps");
  flow_rate(f, 1e-4);
  const nlohmann::json report = f.soil->report();
  EXPECT_GT(report["flow sub-steps per step, most"].get<double>(), 10.0);
  const double* u = f.block->ps.data(Field::pore_pressure);
  double lowest = 1e300, highest = -1e300;
  for (std::size_t i = 0; i < f.block->ps.size(); ++i) {
    lowest = std::min(lowest, u[i]);
    highest = std::max(highest, u[i]);
  }
  EXPECT_GE(lowest, -1e-9 * u0);
  EXPECT_LE(highest, u0 * (1 + 1e-12));
  EXPECT_LT(lowest, 0.5 * u0);  // it did drain
}

TEST(Soil, ASurfacePressurePushesOnTheFreeSurfaceWithItsLoad) {
  // sph.soil.surface_pressure q: the momentum sum of sigma + q I less that of sigma. On a free
  // block (all faces free) the net force vanishes (a uniform pressure on a closed surface), the
  // inside feels nothing, and the columns of the upper half away from the block's sides are
  // pushed down by q times their width within the lattice sum of the surface layer (1 %).
  const Environment env = environment(2);
  const int n = 16;
  const double q = 1e4, dp = env.dp;
  std::vector<std::vector<double>> acc;
  for (const char* load : {"0", "1e4"}) {
    SoilModule soil(soil_parameters(with(elastic, {{"sph.soil.surface_pressure", load},
                                                   {"sph.soil.alpha_pi", "0"}})),
                    env);
    Block b = make_block(env, soil, n);
    soil.initialize(b.ps);
    soil.prepare(b.ps, b.neighbours);
    soil.interact(b.ps, b.neighbours);
    const double* a = b.ps.data(Field::acceleration);
    acc.emplace_back(a, a + 2 * b.ps.size());
    if (acc.size() == 2) {
      const double m = soil.density() * dp * dp;
      const double* x = b.ps.data(Field::position);
      double net[2] = {0, 0}, upper = 0;
      for (std::size_t i = 0; i < b.ps.size(); ++i) {
        const double da[2] = {acc[1][2 * i] - acc[0][2 * i], acc[1][2 * i + 1] - acc[0][2 * i + 1]};
        net[0] += m * da[0];
        net[1] += m * da[1];
        const long col = std::lround(x[2 * i] / dp - 0.5);
        if (x[2 * i + 1] > 0.5 * n * dp && col >= 3 && col < n - 3) upper += m * da[1];
        if (b.interior(i, 3)) {
          EXPECT_NEAR(da[0], 0.0, 1e-9 * q / (soil.density() * dp));
          EXPECT_NEAR(da[1], 0.0, 1e-9 * q / (soil.density() * dp));
        }
      }
      EXPECT_NEAR(net[0], 0.0, 1e-9 * q * n * dp);
      EXPECT_NEAR(net[1], 0.0, 1e-9 * q * n * dp);
      EXPECT_NEAR(upper, -q * (n - 6) * dp, 0.01 * q * (n - 6) * dp);
    }
  }
}

TEST(Soil, AWaterTableMakesTheK0StateEffectiveBelowIt) {
  // sph.soil.water_table z_w in a block of saturated soil (rho 2000 kg/m3, K0 0.5): u = rho_w
  // g (z_w - z) below it and 0 above, sigma_v the total weight above, the effective stress
  // sigma'_v = sigma_v + u and sigma'_h = K0 sigma'_v; the particles hold the total stress.
  Environment env = environment(2);
  env.gravity = {0, -9.81, 0};
  const int n = 10;
  const double dp = env.dp, top = n * dp, z_w = 0.06, g = 9.81, rho = 2000, gamma_w = 1000 * g;
  SoilModule soil(soil_parameters(with(elastic, {{"sph.soil.initial_stress", "k0"},
                                                 {"sph.soil.k0", "0.5"},
                                                 {"sph.soil.density", "2000"},
                                                 {"sph.soil.pore_pressure", "undrained"},
                                                 {"sph.soil.pore_fluid_bulk_modulus", "1e8"},
                                                 {"sph.soil.water_table", "0.06"}})),
                  env);
  Block b = make_block(env, soil, n);
  soil.initialize(b.ps);
  const double* x = b.ps.data(Field::position);
  const double* s = b.ps.data(Field::stress);
  const double* u = b.ps.data(Field::pore_pressure);
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    const double z = x[2 * i + 1], sv = -rho * g * (top - z);
    const double ui = gamma_w * std::max(0.0, z_w - z);
    EXPECT_NEAR(u[i], ui, 1e-9 * gamma_w * top) << i;
    EXPECT_NEAR(s[6 * i + 1], sv, 1e-9 * rho * g * top) << i;
    EXPECT_NEAR(s[6 * i + 0], 0.5 * (sv + ui) - ui, 1e-9 * rho * g * top) << i;
    EXPECT_NEAR(s[6 * i + 2], 0.5 * (sv + ui) - ui, 1e-9 * rho * g * top) << i;
  }
  // It sets the K0 state only, and a water table with no pore pressure would be dropped.
  for (const auto& bad : std::vector<std::map<std::string, std::string>>{
           {{"sph.soil.initial_stress", "zero"}, {"sph.soil.water_table", "0.06"}},
           {{"sph.soil.pore_pressure", "none"}, {"sph.soil.water_table", "0.06"}},
           {{"sph.soil.water_table", "high"}}}) {
    const std::string m = geohazard::testing_support::input_error_message(
        [&] { SoilModule(soil_parameters(with(with(elastic, {{"sph.soil.initial_stress", "k0"}}), bad)), env); });
    EXPECT_NE(m.find("sph.soil.water_table"), std::string::npos) << m;
  }
}

TEST(Soil, OnlySaturatedPoresCarryTheFlow) {
  // Suction above (u = -5 kPa for y > 0.08 m), a hydrostatic u with an excess of 10 kPa below:
  // the unsaturated particles keep their u to the last bit, and no water crosses the phreatic
  // surface (the saturated particles next to it lose none to it: a closed face).
  const int n = 16;
  const double split = 0.08, gamma_w = 1000 * 9.81;
  FlowBlock f = flow_block(
      n, [&](double, double y) { return y > split ? -5e3 : 1e4 + gamma_w * (split - y); },
      {{"sph.soil.hydraulic_conductivity", "1e-6"}}, "flow_unsaturated");
  const std::vector<double> rate = flow_rate(f, 1e-7);
  const double* x = f.block->ps.data(Field::position);
  for (std::size_t i = 0; i < f.block->ps.size(); ++i) {
    const long col = std::lround(x[2 * i] / 0.01 - 0.5);
    if (x[2 * i + 1] > split) {
      EXPECT_EQ(rate[i], 0.0) << i;
    } else if (col >= 3 && col < n - 3 && x[2 * i + 1] > 0.03) {
      // Saturated, inside in x and away from the bottom: phi uniform, a closed top, no flow.
      EXPECT_NEAR(rate[i], 0.0, 1e-9 * 1e8 * 1e-6 / 0.01) << i;
    }
  }
}

TEST(Soil, KozenyCarmanScalesTheFlowWithThePorosityOfTheCurrentVolume) {
  // The quadratic phi of the Laplacian test on a block compressed by 4 % (rho = 1.04 rho_0,
  // incompressible grains: n = 1 - (1 - n_0) 1.04 = 0.376 from n_0 = 0.4): inside, the rate
  // with kozeny_carman is that without times [n^3 / (1 - n)^2] / [n_0^3 / (1 - n_0)^2] =
  // (0.05316 / 0.38938) / (0.064 / 0.36) = 0.7679.
  const int n = 16;
  const double gamma_w = 1000 * 9.81, c = 1e6, top = n * 0.01;
  auto u_of = [&](double x, double y) { return gamma_w * (top - y) + c * (x - 0.08) * (x - 0.08); };
  auto compressed_rate = [&](const std::string& on, const std::string& name) {
    FlowBlock f = flow_block(n, u_of,
                             {{"sph.soil.hydraulic_conductivity", "1e-6"},
                              {"sph.soil.porosity", "0.4"},
                              {"sph.soil.kozeny_carman", on}},
                             name);
    double* rho = f.block->ps.data(Field::density);
    for (std::size_t i = 0; i < f.block->ps.size(); ++i) rho[i] *= 1.04;
    return std::make_pair(flow_rate(f, 1e-7), std::move(f));
  };
  auto [plain, fp] = compressed_rate("false", "kc_off");
  auto [kc, fk] = compressed_rate("true", "kc_on");
  const double n0 = 0.4, ni = 1 - (1 - n0) * 1.04;
  const double factor = ni * ni * ni / ((1 - ni) * (1 - ni)) * (1 - n0) * (1 - n0) / (n0 * n0 * n0);
  EXPECT_NEAR(factor, 0.7679, 1e-4);
  int inside = 0;
  for (std::size_t i = 0; i < fk.block->ps.size(); ++i) {
    if (!fk.block->interior(i, 3)) continue;
    ASSERT_GT(std::abs(plain[i]), 0.0);
    EXPECT_NEAR(kc[i] / plain[i], factor, 1e-9) << i;
    ++inside;
  }
  EXPECT_EQ(inside, (n - 6) * (n - 6));
}
