// Element tests of the mu(I) rheology of the Drucker-Prager cone (materials/drucker_prager.h):
// the friction of a steady shear against mu(I) of its inertial number, its two limits, and the
// transient from the static cone against an independent integration of its rate equation.
#include <gtest/gtest.h>

#include <cmath>

#include "materials/drucker_prager.h"

namespace gm = geohazard::materials;

namespace {
constexpr double deg = M_PI / 180.0;
const gm::Elasticity soil{10e6, 0.3};
constexpr double p0 = 2e3;  // mean effective pressure [Pa]
constexpr double d = 1e-3;  // grain diameter [m]
constexpr double rho_s = 2500;
constexpr double i0 = 0.3;
const double phi_s = 30 * deg, phi_2 = 40 * deg;

/// The cone's friction 3 alpha of the plane-strain match (Bui et al. 2008), written out here.
double cone_mu(double phi) {
  const double t = std::tan(phi);
  return 3 * t / std::sqrt(9 + 12 * t * t);
}

gm::DruckerPrager mu_i_law(double grain_diameter = d) {
  gm::Strength st;
  st.phi0 = st.phir = phi_s;
  return gm::DruckerPrager(soil, st, gm::DruckerPragerMatch::plane_strain,
                           gm::InertialFriction{std::tan(phi_2), i0, grain_diameter, rho_s});
}

/// A pure shear d_eps = diag(e, -e, 0) per step: gamma_dot = sqrt(2 D : D) = 2 e / dt, no spin,
/// no volume change (so p stays p0 with psi = 0). Returns sqrt(J2) / p after `steps`.
double shear_ratio(const gm::DruckerPrager& law, gm::PlasticState& s, double gamma_dot, double dt,
                   int steps) {
  gm::Tensor2 de = gm::Tensor2::Zero();
  de(0, 0) = 0.5 * gamma_dot * dt;
  de(1, 1) = -de(0, 0);
  for (int n = 0; n < steps; ++n) law.update(s, de, gm::Tensor2::Zero(), dt);
  return std::sqrt(gm::j2(s.stress)) / gm::mean_pressure(s.stress);
}

double mu_of_i(double I) {
  const double mu_s = cone_mu(phi_s), mu_2 = cone_mu(phi_2);
  return mu_s + (mu_2 - mu_s) * I / (i0 + I);
}
}  // namespace

TEST(MuOfI, SteadyShearHoldsTheFrictionOfItsInertialNumber) {
  // Steady plastic flow: D^p = D, so sqrt(J2) = mu(I) p with I = gamma_dot d / sqrt(p / rho_s)
  // (Jop et al. 2006). The rate is inside the return (backward Euler), so the steady state is
  // exact at any time step, here from 1e-6 s to 1e-2 s.
  const gm::DruckerPrager law = mu_i_law();
  EXPECT_NEAR(law.mu_limit(), cone_mu(phi_2), 1e-14);
  for (double I : {1e-4, 1e-3, 1e-2, 0.1, 1.0, 10.0})
    for (double dt : {1e-6, 1e-4, 1e-2}) {
      const double gamma_dot = I * std::sqrt(p0 / rho_s) / d;
      // Enough steps for a total strain of 50 times the elastic strain at the limit.
      const int steps =
          std::max(20, int(50 * cone_mu(phi_2) * p0 / soil.shear_modulus() / (gamma_dot * dt)));
      gm::PlasticState s;
      s.stress = -p0 * gm::Tensor2::Identity();
      const double ratio = shear_ratio(law, s, gamma_dot, dt, std::min(steps, 200000));
      EXPECT_NEAR(ratio, mu_of_i(I), 1e-9) << "I " << I << " dt " << dt;
      EXPECT_NEAR(gm::mean_pressure(s.stress), p0, 1e-9 * p0);
    }
}

TEST(MuOfI, SlowFlowHoldsTheStaticConeAndFastFlowTheLimit) {
  const gm::DruckerPrager law = mu_i_law();
  gm::Strength st;
  st.phi0 = st.phir = phi_s;
  const gm::DruckerPrager coulomb(soil, st, gm::DruckerPragerMatch::plane_strain);
  const double slow = 1e-9 * std::sqrt(p0 / rho_s) / d, fast = 1e7 * std::sqrt(p0 / rho_s) / d;
  gm::PlasticState a, b, c;
  a.stress = b.stress = c.stress = -p0 * gm::Tensor2::Identity();
  // 2e-3 of strain in 400 steps: the static cone is reached after about 1e-4.
  const double dt_slow = 2e-3 / slow / 400, dt_fast = 2e-3 / fast / 400;
  EXPECT_NEAR(shear_ratio(law, a, slow, dt_slow, 400), cone_mu(phi_s), 1e-8);
  EXPECT_NEAR(shear_ratio(coulomb, b, slow, dt_slow, 400), cone_mu(phi_s), 1e-12);
  EXPECT_NEAR(shear_ratio(law, c, fast, dt_fast, 400), cone_mu(phi_2), 1e-6);
  // Without a time increment the law is the rate-independent cone, bit for bit.
  gm::PlasticState e, f;
  e.stress = f.stress = -p0 * gm::Tensor2::Identity();
  gm::Tensor2 de = gm::Tensor2::Zero();
  de(0, 0) = 1e-5, de(1, 1) = -1e-5;
  for (int n = 0; n < 30; ++n) {
    law.update(e, de, gm::Tensor2::Zero(), 0.0);
    coulomb.update(f, de, gm::Tensor2::Zero());
  }
  EXPECT_EQ(e.stress, f.stress);
  EXPECT_EQ(e.eps_p, f.eps_p);
}

TEST(MuOfI, TransientFromTheStaticConeConvergesToItsRateEquationAtFirstOrder) {
  // From the static cone, a pure shear at gamma_dot: tau = sqrt(J2) obeys
  //   d tau / dt = G (gamma_dot - gamma_p_dot(tau)),
  //   gamma_p_dot(tau) = I(mu) sqrt(p / rho_s) / d,  I(mu) = I_0 (mu - mu_s) / (mu_2 - mu),
  // mu = tau / p, integrated here by RK4 at 1e-4 of the relaxation time. The law's backward
  // Euler must approach it at first order in dt, without overshoot at any dt.
  const gm::DruckerPrager law = mu_i_law();
  const double G = soil.shear_modulus(), mu_s = cone_mu(phi_s), mu_2 = cone_mu(phi_2);
  const double gamma_dot = 0.05 * std::sqrt(p0 / rho_s) / d;  // steady I = 0.05
  auto rate = [&](double tau) {
    const double mu = tau / p0;
    return G * (gamma_dot - i0 * (mu - mu_s) / (mu_2 - mu) * std::sqrt(p0 / rho_s) / d);
  };
  // Relaxation time: 1 / (G d gamma_p_dot / d tau) at the steady state.
  const double I_ss = 0.05, mu_ss = mu_of_i(I_ss);
  const double t_r = 1.0 / (G * i0 * (mu_2 - mu_s) / ((mu_2 - mu_ss) * (mu_2 - mu_ss)) / p0 *
                            std::sqrt(p0 / rho_s) / d);
  const double T = 3 * t_r;
  double tau = mu_s * p0;
  const int n_rk = 30000;
  const double h = T / n_rk;
  for (int n = 0; n < n_rk; ++n) {
    const double k1 = rate(tau), k2 = rate(tau + 0.5 * h * k1), k3 = rate(tau + 0.5 * h * k2),
                 k4 = rate(tau + h * k3);
    tau += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  ASSERT_GT(tau, mu_s * p0 + 0.9 * (mu_ss - mu_s) * p0);  // three relaxation times: near steady
  double err[3];
  int k = 0;
  for (int steps : {30, 60, 120}) {
    gm::PlasticState s;
    s.stress = -p0 * gm::Tensor2::Identity();
    // Onto the static cone first (the rate-independent law), then the transient.
    gm::Tensor2 de = gm::Tensor2::Zero();
    de(0, 0) = 1e-4, de(1, 1) = -1e-4;
    gm::Strength st;
    st.phi0 = st.phir = phi_s;
    const gm::DruckerPrager coulomb(soil, st, gm::DruckerPragerMatch::plane_strain);
    for (int n = 0; n < 5; ++n) coulomb.update(s, de, gm::Tensor2::Zero());
    ASSERT_NEAR(std::sqrt(gm::j2(s.stress)) / p0, mu_s, 1e-12);
    double peak = 0;
    for (int n = 0; n < steps; ++n) {
      peak = std::max(peak, shear_ratio(law, s, gamma_dot, T / steps, 1));
    }
    EXPECT_LE(peak, mu_ss + 1e-12) << steps;  // monotone approach, no overshoot
    err[k++] = std::abs(std::sqrt(gm::j2(s.stress)) - tau) / ((mu_ss - mu_s) * p0);
  }
  EXPECT_LT(err[2], 0.01);  // measured 0.0078 / 0.0039 / 0.0019 at t_r / 10, / 20, / 40
  EXPECT_NEAR(err[0] / err[1], 2.0, 0.3);
  EXPECT_NEAR(err[1] / err[2], 2.0, 0.3);
}
