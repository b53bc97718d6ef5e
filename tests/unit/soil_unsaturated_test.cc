// The SPH soil module's unsaturated pore water (sph/soil_unsaturated.cc and the unsaturated
// path of sph/soil_pore_flow.cc) against exact properties: the water content and its inverse,
// Bishop's chi, the hydrostatic suction above a water table, and the rule that an unsaturated
// free surface lets no water out.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "sph/soil.h"
#include "tests/unit/soil_test_support.h"

using namespace geohazard;
using namespace geohazard::sph;
using namespace geohazard::sph::soil_test;

namespace {
const std::map<std::string, std::string> van_genuchten = {{"sph.soil.retention", "van_genuchten"},
                                                          {"sph.soil.g_a", "2"},
                                                          {"sph.soil.g_n", "1.6"},
                                                          {"sph.soil.g_l", "0.5"},
                                                          {"sph.soil.residual_saturation", "0.1"},
                                                          {"sph.soil.porosity", "0.35"}};
const std::map<std::string, std::string> gardner = {
    {"sph.soil.retention", "gardner"}, {"sph.soil.g_a", "1"}, {"sph.soil.porosity", "0.4"}};

std::map<std::string, std::string> consolidating(const std::map<std::string, std::string>& law) {
  return with(with(elastic, {{"sph.soil.pore_pressure", "consolidating"},
                             {"sph.soil.pore_fluid_bulk_modulus", "1e8"},
                             {"sph.soil.pore_fluid_density", "1000"}}),
              law);
}

Environment gravity_environment() {
  Environment env = environment(2);
  env.gravity = {0, -9.81, 0};
  return env;
}
}  // namespace

TEST(SoilUnsaturated, TheWaterContentHasOnePorePressureAndItsCapacityIsItsDerivative) {
  // theta(u) = n S(u / gamma_w) + u / K_f, strictly increasing: from any guess the inverse
  // returns u to 1e-9 of the suction range, and d theta / du matches a central difference.
  const Environment env = gravity_environment();
  for (const auto& law : {van_genuchten, gardner}) {
    SoilModule soil(soil_parameters(consolidating(law)), env);
    const SoilMaterial& m = soil.materials().front();
    ASSERT_TRUE(m.unsaturated);
    for (double u : {-5e5, -1e5, -2e4, -3e3, -50.0, -1e-3, 0.0, 1e2, 4e4}) {
      const double theta = soil.water_content(m, u);
      for (double guess : {0.0, -1e4, 2 * u, 1e5})
        EXPECT_NEAR(soil.pore_pressure_at(m, theta, guess), u, 1e-9 * 5e5) << u << " " << guess;
      if (std::abs(u) >= 1) {  // away from psi = 0, where Gardner's capacity jumps
        const double du = 1e-6 * std::abs(u);
        const double numeric =
            (soil.water_content(m, u + du) - soil.water_content(m, u - du)) / (2 * du);
        EXPECT_NEAR(soil.water_capacity(m, u), numeric, 1e-5 * numeric) << u;
      }
    }
    // Saturated: S = 1, theta = n + u / K_f.
    EXPECT_NEAR(soil.water_content(m, 4e4), m.porosity + 4e4 / 1e8, 1e-15);
  }
}

TEST(SoilUnsaturated, BishopsChiIsTheSaturationUnderSuctionAndOneOtherwise) {
  const Environment env = gravity_environment();
  SoilModule soil(soil_parameters(consolidating(van_genuchten)), env);
  const SoilMaterial& m = soil.materials().front();
  const double gamma_w = 1000 * 9.81;
  EXPECT_EQ(soil.bishop_chi(m, 1e4), 1.0);
  EXPECT_EQ(soil.bishop_chi(m, 0.0), 1.0);
  const double u = -gamma_w * 0.8;
  EXPECT_DOUBLE_EQ(soil.bishop_chi(m, u), m.retention.saturation(-0.8));
  EXPECT_LT(soil.bishop_chi(m, u), 0.9);
  // A material without a retention law keeps the total stress sigma' - u I at any u.
  SoilModule dry(soil_parameters(consolidating({})), env);
  EXPECT_EQ(dry.bishop_chi(dry.materials().front(), u), 1.0);
}

TEST(SoilUnsaturated, AboveAWaterTableTheSoilHoldsItsHydrostaticSuctionAtRest) {
  // u = rho_w g (z_w - z) everywhere, negative above z_w; sigma'_v = sigma_v + S u, so the
  // particles hold sigma_v and sigma'_h - S u. phi is uniform: the flow changes no u inside,
  // and the free surfaces of the unsaturated particles let no water out (a drained surface at
  // u = 0 would suck the top rows up to saturation).
  Environment env = gravity_environment();
  const int n = 12;
  const double dp = env.dp, top = n * dp, z_w = 0.02, g = 9.81, rho = 2000, gamma_w = 1000 * g;
  SoilModule soil(
      soil_parameters(with(consolidating(gardner), {{"sph.soil.initial_stress", "k0"},
                                                    {"sph.soil.k0", "0.5"},
                                                    {"sph.soil.density", "2000"},
                                                    {"sph.soil.g_a", "10"},
                                                    {"sph.soil.hydraulic_conductivity", "1e-4"},
                                                    {"sph.soil.water_table", "0.02"}})),
      env);
  Block b = make_block(env, soil, n);
  soil.initialize(b.ps);
  const SoilMaterial& m = soil.materials().front();
  const double* x = b.ps.data(Field::position);
  const double* s = b.ps.data(Field::stress);
  double* u = b.ps.data(Field::pore_pressure);
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    const double z = x[2 * i + 1], sv = -rho * g * (top - z), ui = gamma_w * (z_w - z);
    const double chi = z > z_w ? m.retention.saturation(z_w - z) : 1.0;
    EXPECT_NEAR(u[i], ui, 1e-9 * gamma_w * top) << i;
    EXPECT_NEAR(s[6 * i + 1], sv, 1e-9 * rho * g * top) << i;
    EXPECT_NEAR(s[6 * i + 0], 0.5 * (sv + chi * ui) - chi * ui, 1e-9 * rho * g * top) << i;
  }
  const std::vector<double> before(u, u + b.ps.size());
  soil.configuration_rates(b.ps, b.neighbours);
  // One flow sub-step of 1e-5 s: the drained rule at the unsaturated top (u = -1.2 kPa)
  // would raise u there by about 1e-2 Pa.
  soil.update_configuration(b.ps, 1e-5);
  int checked = 0;
  for (std::size_t i = 0; i < b.ps.size(); ++i) {
    // The saturated rows at the block's free bottom and sides drain (a seepage face), and
    // their neighbours see it; the unsaturated soil above them stays at rest.
    if (x[2 * i + 1] < 3 * dp) continue;
    EXPECT_NEAR(u[i], before[i], 1e-6) << i << " z " << x[2 * i + 1];
    ++checked;
  }
  EXPECT_EQ(checked, n * (n - 3));
}
