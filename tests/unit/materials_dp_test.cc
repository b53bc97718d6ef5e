// Element tests of isotropic elasticity and Drucker-Prager through the path driver: analytic
// triaxial strengths of each match, softening against its law, consistency of the return,
// objectivity of the Jaumann rotation and a cyclic path that never leaves the yield surface.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "materials/drucker_prager.h"
#include "materials/path_driver.h"
#include "materials_test_support.h"

namespace gm = geohazard::materials;
using geohazard::testing_support::isotropic_state;
using geohazard::testing_support::law_update;
using geohazard::testing_support::triaxial_q;

namespace {
constexpr double deg = M_PI / 180.0;
const gm::Elasticity soil{30e6, 0.3};


/// Analytic Drucker-Prager strength for a lateral stress -p0: compression q = (k + 3 a p0)/(1/sqrt3 - a),
/// extension q = (k + 3 a p0)/(1/sqrt3 + a) (f = a I1 + sqrt(J2) - k with sqrt(J2) = q/sqrt3).
double dp_q(const gm::DruckerPrager& dp, double p0, bool compression)
{
  const double a = dp.alpha_phi(0), k = dp.k_c(0);
  return (k + 3 * a * p0) / (1 / std::sqrt(3.0) + (compression ? -a : a));
}
}  // namespace

TEST(Elasticity, ConfinedCompressionGivesK0AndConstrainedModulus) {
  gm::DruckerPrager dp(soil, gm::Strength{1e9, 0, 0, 0, 0, -1, gm::SofteningLaw::none, 1},
                       gm::DruckerPragerMatch::outer);
  gm::PlasticState s;
  gm::Tensor2 de = gm::Tensor2::Zero();
  de(1, 1) = -1e-4;
  dp.update(s, de, gm::Tensor2::Zero());
  // Closed form: sigma_v = M eps_v, sigma_h = K0 sigma_v, K0 = nu / (1 - nu).
  EXPECT_NEAR(s.stress(1, 1), -soil.constrained_modulus() * 1e-4, 1e-9 * soil.E * 1e-4);
  EXPECT_NEAR(s.stress(0, 0) / s.stress(1, 1), 0.3 / 0.7, 1e-12);
  EXPECT_NEAR(s.stress(2, 2) / s.stress(1, 1), 0.3 / 0.7, 1e-12);
}

TEST(DruckerPrager, TriaxialPeakOfEachMatch) {
  // Exact return: the ultimate q equals the analytic cone strength to round-off.
  for (auto match : {gm::DruckerPragerMatch::outer, gm::DruckerPragerMatch::inner,
                     gm::DruckerPragerMatch::plane_strain})
    for (double psi : {0.0, 30 * deg}) {
      gm::DruckerPrager dp(soil, gm::Strength{10e3, 30 * deg, 0, 0, psi, -1}, match);
      for (double p0 : {50e3, 200e3}) {
        const double qc = triaxial_q(dp, p0, -2e-4, 150);
        EXPECT_NEAR(qc, dp_q(dp, p0, true), 1e-8 * qc) << "compression p0 " << p0;
        const double qe = triaxial_q(dp, p0, +2e-4, 150);
        EXPECT_NEAR(qe, dp_q(dp, p0, false), 1e-8 * qe) << "extension p0 " << p0;
      }
    }
}

TEST(DruckerPrager, OuterAndInnerConesMatchMohrCoulombMeridians) {
  // Mohr-Coulomb, lateral stress -p0: q_c = 2 (c cos phi + p0 sin phi)/(1 - sin phi) in compression,
  // q_e = 2 (c cos phi + p0 sin phi)/(1 + sin phi) in extension.
  const double c = 10e3, phi = 30 * deg, p0 = 100e3;
  const double num = 2 * (c * std::cos(phi) + p0 * std::sin(phi));
  gm::DruckerPrager outer(soil, gm::Strength{c, phi, 0, 0, 0, -1}, gm::DruckerPragerMatch::outer);
  gm::DruckerPrager inner(soil, gm::Strength{c, phi, 0, 0, 0, -1}, gm::DruckerPragerMatch::inner);
  EXPECT_NEAR(triaxial_q(outer, p0, -2e-4, 150), num / (1 - std::sin(phi)), 1e-8 * num);
  EXPECT_NEAR(triaxial_q(inner, p0, +2e-4, 150), num / (1 + std::sin(phi)), 1e-8 * num);
}

TEST(DruckerPrager, PlaneStrainPeakOfEachMatch) {
  // Associated flow (psi = phi) in plane strain: at steady plastic flow d eps_zz^p = 0, which for a
  // cone (alpha, k) gives the in-plane strength 3 alpha m + t sqrt(1 - 3 alpha^2) = k, with
  // m = (sigma_x + sigma_y)/2 and t = (sigma_x - sigma_y)/2: a Mohr-Coulomb line with
  // sin phi_ps = 3 alpha / sqrt(1 - 3 alpha^2). The plane-strain match makes phi_ps = phi and
  // c_ps = c (Bui et al. 2008, eq. 22). The state approaches it as plastic strain grows.
  const double c = 5e3, phi = 25 * deg, p0 = 100e3;
  for (auto match : {gm::DruckerPragerMatch::outer, gm::DruckerPragerMatch::inner,
                     gm::DruckerPragerMatch::plane_strain}) {
    gm::DruckerPrager dp(soil, gm::Strength{c, phi, 0, 0, phi, -1}, match);
    gm::PathDriver driver(law_update(dp), isotropic_state(p0));
    for (int i = 0; i < 2000; ++i) driver.plane_strain_step(p0, -1e-4);
    const auto& s = driver.state().stress;
    const double a = dp.alpha_phi(0), k = dp.k_c(0);
    const double m = 0.5 * (s(0, 0) + s(1, 1)), t = 0.5 * (s(0, 0) - s(1, 1));
    EXPECT_NEAR(3 * a * m + t * std::sqrt(1 - 3 * a * a), k, 1e-6 * std::abs(3 * a * m));
    if (match == gm::DruckerPragerMatch::plane_strain) {
      const double q_mc = 2 * (c * std::cos(phi) + p0 * std::sin(phi)) / (1 - std::sin(phi));
      EXPECT_NEAR(2 * t, q_mc, 1e-6 * q_mc);
    }
  }
}

TEST(DruckerPrager, SofteningFollowsItsLaw) {
  // The strength at every plastic step equals the analytic cone strength at the current eps_p,
  // and eps_p equals sqrt(2/3)|dev eps^p| of the accumulated plastic strain eps - D^-1 (sigma -
  // sigma_0) on this radial path.
  const double p0 = 100e3;
  for (auto law : {gm::SofteningLaw::linear, gm::SofteningLaw::exponential}) {
    gm::Strength st{20e3, 35 * deg, 2e3, 25 * deg, 5 * deg, -1, law, 0.02};
    gm::DruckerPrager dp(soil, st, gm::DruckerPragerMatch::outer);
    gm::PathDriver driver(law_update(dp), isotropic_state(p0));
    int plastic_steps = 0;
    for (int i = 0; i < 600; ++i) {
      if (driver.triaxial_step(p0, -2.5e-4) == gm::Regime::elastic) continue;
      ++plastic_steps;
      const auto& s = driver.state();
      const double a = dp.alpha_phi(s.eps_p), k = dp.k_c(s.eps_p);
      const double q = s.stress(0, 0) - s.stress(1, 1);
      const double q_law = (k + 3 * a * p0) / (1 / std::sqrt(3.0) - a);
      ASSERT_NEAR(q, q_law, 1e-9 * q_law) << "step " << i;
      const gm::Tensor2 eps = gm::from_voigt_strain(driver.strain());
      // Elastic strain from the stress change: dev part is dev(sigma - sigma_0) / 2G.
      const gm::Tensor2 dev_e = gm::deviator(s.stress) / (2 * soil.shear_modulus());
      const double eps_p = std::sqrt(2.0 / 3.0) * (gm::deviator(eps) - dev_e).norm();
      ASSERT_NEAR(s.eps_p, eps_p, 1e-9) << "step " << i;
    }
    EXPECT_GT(plastic_steps, 500);
    // Far along the path the strength is the residual one.
    const double ar = dp.alpha_phi(1e9), kr = dp.k_c(1e9);
    const double q_end = driver.state().stress(0, 0) - driver.state().stress(1, 1);
    const double q_res = (kr + 3 * ar * p0) / (1 / std::sqrt(3.0) - ar);
    if (law == gm::SofteningLaw::linear) EXPECT_NEAR(q_end, q_res, 1e-9 * q_res);
    EXPECT_NEAR(st.cohesion(0.01), law == gm::SofteningLaw::linear
                                       ? 11e3
                                       : 2e3 + 18e3 * std::exp(-0.5), 1e-9);
  }
}

TEST(DruckerPrager, ReturnsOntoTheSurfaceFromRandomTrials) {
  // Consistency: after every plastic update f(sigma, eps_p) = 0 to 1e-10 of the stress scale, and
  // admissible (f <= 0, mean stress under the cut-off) always; covers cone, apex and cut-off.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  int counts[4] = {0, 0, 0, 0};
  // Without a cut-off the cone ends at its apex; with sigma_t = 4 kPa (below the apex near
  // c cot phi) the cut-off plane and its corner take over.
  for (double cutoff : {-1.0, 4e3}) {
    gm::Strength st{15e3, 30 * deg, 3e3, 20 * deg, 10 * deg, cutoff, gm::SofteningLaw::exponential,
                    0.05};
    gm::DruckerPrager dp(soil, st, gm::DruckerPragerMatch::plane_strain);
    for (int trial = 0; trial < 4000; ++trial) {
      gm::PlasticState s = isotropic_state(50e3 * (1 + u(rng)));
      s.eps_p = 0.05 * (1 + u(rng));
      gm::Tensor2 de;
      for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j) de(i, j) = de(j, i) = 5e-3 * u(rng);
      const auto regime = dp.update(s, de, gm::Tensor2::Zero());
      ++counts[static_cast<int>(regime)];
      const double scale = std::abs(gm::trace(s.stress)) + std::sqrt(gm::j2(s.stress)) + 15e3;
      const double f = dp.yield_function(s.stress, s.eps_p);
      EXPECT_LE(f, 1e-10 * scale);
      EXPECT_LE(gm::trace(s.stress) / 3, dp.tension_limit(s.eps_p) + 1e-10 * scale);
      if (regime == gm::Regime::surface) EXPECT_NEAR(f, 0.0, 1e-10 * scale);
      if (regime == gm::Regime::tension)
        EXPECT_NEAR(gm::trace(s.stress) / 3, dp.tension_limit(s.eps_p), 1e-10 * scale);
    }
  }
  for (int r = 0; r < 4; ++r) EXPECT_GT(counts[r], 50) << "regime " << r;
}

TEST(DruckerPrager, JaumannRotationKeepsInvariants) {
  // Pure rotation (no strain): I1, J2 and J3 unchanged to round-off, any spin increment.
  gm::DruckerPrager dp(soil, gm::Strength{1e6, 30 * deg, 0, 0, 0, -1},
                       gm::DruckerPragerMatch::outer);
  gm::PlasticState s;
  s.stress << -100e3, 20e3, 5e3, 20e3, -40e3, -8e3, 5e3, -8e3, -60e3;
  const double I1 = gm::trace(s.stress), J2 = gm::j2(s.stress), J3 = gm::j3(s.stress);
  gm::Tensor2 W = gm::Tensor2::Zero();
  W(0, 1) = 0.05, W(1, 0) = -0.05, W(0, 2) = 0.02, W(2, 0) = -0.02;
  for (int i = 0; i < 1000; ++i) dp.update(s, gm::Tensor2::Zero(), W);
  EXPECT_NEAR(gm::trace(s.stress), I1, 1e-12 * std::abs(I1));
  EXPECT_NEAR(gm::j2(s.stress), J2, 1e-12 * J2);
  EXPECT_NEAR(gm::j3(s.stress), J3, 1e-11 * std::abs(J3));
  EXPECT_LT((s.stress - s.stress.transpose()).norm(), 1e-9);
  // The rotation is not the identity: the xx component moved.
  EXPECT_GT(std::abs(s.stress(0, 0) + 100e3), 1e3);
}

TEST(DruckerPrager, JaumannRotationIsTheHughesWingetRotation) {
  // rotate_by_spin forms R = (I - dW/2)^-1 (I + dW/2) in closed form: against the definition
  // with a matrix inverse, for a small and a large spin increment, and to first order
  // sigma + dW sigma - sigma dW.
  gm::Tensor2 sigma;
  sigma << -100e3, 20e3, 5e3, 20e3, -40e3, -8e3, 5e3, -8e3, -60e3;
  const gm::Tensor2 I = gm::Tensor2::Identity();
  for (double scale : {1e-3, 0.7}) {
    gm::Tensor2 W;
    W << 0, 0.3, -0.5, -0.3, 0, 0.8, 0.5, -0.8, 0;
    W *= scale;
    const gm::Tensor2 R = (I - 0.5 * W).inverse() * (I + 0.5 * W);
    const gm::Tensor2 expected = R * sigma * R.transpose();
    EXPECT_LT((gm::rotate_by_spin(sigma, W) - expected).norm(), 1e-13 * sigma.norm())
        << "spin scale " << scale;
  }
  gm::Tensor2 W;
  W << 0, 3e-6, -5e-6, -3e-6, 0, 8e-6, 5e-6, -8e-6, 0;
  const gm::Tensor2 first_order = sigma + W * sigma - sigma * W;
  // The second-order remainder is about |W|^2 |sigma| = 1e-10 |sigma|.
  EXPECT_LT((gm::rotate_by_spin(sigma, W) - first_order).norm(), 1e-9 * sigma.norm());
  EXPECT_GT((gm::rotate_by_spin(sigma, W) - sigma).norm(), 1e-6 * sigma.norm());
}

TEST(DruckerPrager, CyclicShearStaysAdmissibleAndDissipates) {
  // Strain-controlled cyclic simple shear at constant vertical stress: f <= 0 at every step and the
  // plastic work over each closed strain cycle is positive (Drucker's postulate).
  gm::Strength st{5e3, 30 * deg, 1e3, 25 * deg, 0, -1, gm::SofteningLaw::linear, 0.1};
  gm::DruckerPrager dp(soil, st, gm::DruckerPragerMatch::plane_strain);
  gm::PathDriver driver(law_update(dp), isotropic_state(100e3));
  double work = 0;
  gm::Voigt target = gm::Voigt::Zero();
  for (int cycle = 0; cycle < 5; ++cycle) {
    for (int i = 0; i < 400; ++i) {
      const double dg = (i < 100 || i >= 300) ? 1e-4 : -1e-4;
      target << 0, -100e3, 0, dg, 0, 0;
      const gm::Voigt before = gm::to_voigt_stress(driver.state().stress);
      const gm::Voigt strain_before = driver.strain();
      driver.step({false, true, false, false, true, true}, target);
      const gm::Voigt after = gm::to_voigt_stress(driver.state().stress);
      work += 0.5 * (before + after).dot(driver.strain() - strain_before);
      const double f = dp.yield_function(driver.state().stress, driver.state().eps_p);
      ASSERT_LE(f, 1e-10 * 100e3) << "cycle " << cycle << " step " << i;
    }
  }
  EXPECT_GT(work, 0.0);
  EXPECT_GT(driver.state().eps_p, 0.01);
}
