// Element tests of Mohr-Coulomb: triaxial compression runs along the sigma_1 = sigma_2 edge and
// extension along sigma_2 = sigma_3 (corner returns), plane strain on the main plane, the apex in
// tension, consistency from random trials, strength reduction and the consistent tangent.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "materials/mohr_coulomb.h"
#include "materials/path_driver.h"
#include "materials_test_support.h"

namespace gm = geohazard::materials;
using geohazard::testing_support::isotropic_state;
using geohazard::testing_support::law_update;
using geohazard::testing_support::triaxial_q;

namespace {
constexpr double deg = M_PI / 180.0;
const gm::Elasticity soil{50e6, 0.25};

}  // namespace

TEST(MohrCoulomb, TriaxialCompressionAndExtensionPeaks) {
  // q_c = 2 (c cos phi + p0 sin phi)/(1 - sin phi), q_e = 2 (c cos phi + p0 sin phi)/(1 + sin phi).
  for (double psi : {0.0, 10 * deg, 30 * deg})
    for (double p0 : {30e3, 300e3}) {
      const double c = 10e3, phi = 30 * deg;
      gm::MohrCoulomb mc(soil, gm::Strength{c, phi, 0, 0, psi, -1});
      const double num = 2 * (c * std::cos(phi) + p0 * std::sin(phi));
      EXPECT_NEAR(triaxial_q(mc, p0, -2e-4, 150), num / (1 - std::sin(phi)), 1e-8 * num)
          << "compression psi " << psi << " p0 " << p0;
      EXPECT_NEAR(triaxial_q(mc, p0, +2e-4, 150), num / (1 + std::sin(phi)), 1e-8 * num)
          << "extension psi " << psi << " p0 " << p0;
    }
}

TEST(MohrCoulomb, PlaneStrainPeak) {
  // Plane strain, associated or not: the ultimate state lies on the main plane with sigma_zz the
  // intermediate stress; sigma_x - sigma_y equals the compression formula (sigma_1 = -p0).
  const double c = 5e3, phi = 25 * deg, p0 = 100e3;
  for (double psi : {0.0, phi}) {
    gm::MohrCoulomb mc(soil, gm::Strength{c, phi, 0, 0, psi, -1});
    gm::PathDriver driver(law_update(mc), isotropic_state(p0));
    for (int i = 0; i < 300; ++i) driver.plane_strain_step(p0, -1e-4);
    const auto& s = driver.state().stress;
    const double q_mc = 2 * (c * std::cos(phi) + p0 * std::sin(phi)) / (1 - std::sin(phi));
    EXPECT_NEAR(s(0, 0) - s(1, 1), q_mc, 1e-8 * q_mc) << "psi " << psi;
    EXPECT_LT(s(2, 2), s(0, 0));
    EXPECT_GT(s(2, 2), s(1, 1));
  }
}

TEST(MohrCoulomb, TensionReturnsToTheApex) {
  // Isotropic extension beyond the apex: sigma = c cot(phi) I.
  const double c = 10e3, phi = 30 * deg;
  gm::MohrCoulomb mc(soil, gm::Strength{c, phi, 0, 0, 0, -1});
  gm::PlasticState s = isotropic_state(0);
  const auto regime = mc.update(s, 1e-2 * gm::Tensor2::Identity(), gm::Tensor2::Zero());
  EXPECT_EQ(regime, gm::Regime::apex);
  EXPECT_NEAR(s.stress(0, 0), c / std::tan(phi), 1e-9 * c);
  EXPECT_NEAR(s.stress(0, 1), 0.0, 1e-9 * c);
}

TEST(MohrCoulomb, ReturnsOntoTheSurfaceFromRandomTrials) {
  // f = 0 to 1e-10 of the stress scale after each plastic update, over all return types.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  gm::Strength st{15e3, 30 * deg, 3e3, 20 * deg, 10 * deg, -1, gm::SofteningLaw::linear, 0.05};
  gm::MohrCoulomb mc(soil, st);
  int plastic = 0, apex = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    gm::PlasticState s = isotropic_state(50e3 * (1 + u(rng)));
    s.eps_p = 0.05 * (1 + u(rng));
    gm::Tensor2 de;
    for (int i = 0; i < 3; ++i)
      for (int j = i; j < 3; ++j) de(i, j) = de(j, i) = 3e-3 * u(rng);
    const auto regime = mc.update(s, de, gm::Tensor2::Zero());
    const double scale = s.stress.norm() + 15e3;
    const double f = mc.yield_function(s.stress, s.eps_p);
    EXPECT_LE(f, 1e-10 * scale);
    if (regime != gm::Regime::elastic) {
      ++plastic;
      EXPECT_NEAR(f, 0.0, 1e-10 * scale);
    }
    apex += regime == gm::Regime::apex;
  }
  EXPECT_GT(plastic, 1000);
  EXPECT_GT(apex, 10);
}

TEST(MohrCoulomb, StrengthReductionScalesTanPhiAndCohesion) {
  gm::Strength st{10e3, 20 * deg, 0, 0, 0, -1};
  const gm::Strength r = st.reduced(1.4);
  EXPECT_NEAR(r.cohesion(0), 10e3 / 1.4, 1e-9);
  EXPECT_NEAR(r.tan_friction(0), std::tan(20 * deg) / 1.4, 1e-14);
}

TEST(MohrCoulomb, ConsistentTangentPredictsTheStressChange) {
  // On the main plane the tangent predicts sigma(eps + d) - sigma(eps) to second order in d.
  gm::MohrCoulomb mc(soil, gm::Strength{5e3, 30 * deg, 0, 0, 5 * deg, -1});
  gm::PlasticState s0 = isotropic_state(100e3);
  gm::Tensor2 de = gm::Tensor2::Zero();
  de(0, 0) = 3e-3, de(1, 1) = -6e-3, de(2, 2) = 0.4e-3, de(0, 1) = 2e-4;
  gm::PlasticState a = s0;
  gm::Tangent C;
  ASSERT_NE(mc.update(a, de, gm::Tensor2::Zero(), &C), gm::Regime::elastic);
  gm::Voigt d;
  d << 1e-6, -2e-6, 0.5e-6, 1e-6, 0, 0;
  gm::PlasticState b = s0;
  mc.update(b, de + gm::from_voigt_strain(d), gm::Tensor2::Zero());
  const gm::Voigt change = gm::to_voigt_stress(b.stress) - gm::to_voigt_stress(a.stress);
  EXPECT_LT((change - C * d).norm(), 1e-3 * change.norm());
  // And it is softer than the elastic tangent along the plastic flow.
  EXPECT_LT((C * d).norm(), (soil.tangent() * d).norm());
}

TEST(MohrCoulomb, PlaneStrainReturnAgreesWithTheGeneralOneInARotatedFrame) {
  // A plane-strain trial (t_xz = t_yz = 0) takes the closed-form principal decomposition; the
  // same trial turned by a 3D rotation takes Eigen's general solver. The law is isotropic, so
  // turning the second result back must give the first, in every regime (main plane, both
  // edges, apex, elastic).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const gm::MohrCoulomb mc(soil, gm::Strength{10e3, 30 * deg, 0, 0, 10 * deg, -1});
  const Eigen::Matrix3d R =
      Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  int regimes[4] = {0, 0, 0, 0};
  for (int k = 0; k < 4000; ++k) {
    gm::Tensor2 t = gm::Tensor2::Zero();
    t(0, 0) = 200e3 * u(rng) - 100e3;
    t(1, 1) = 200e3 * u(rng) - 100e3;
    t(2, 2) = 200e3 * u(rng) - 100e3;
    t(0, 1) = t(1, 0) = 80e3 * u(rng);
    gm::Tensor2 plane, turned;
    const gm::Regime r = mc.frozen_return(t, 0.0, plane);
    const gm::Regime rr = mc.frozen_return(R * t * R.transpose(), 0.0, turned);
    EXPECT_EQ(r, rr) << "trial " << k;
    const gm::Tensor2 back = R.transpose() * turned * R;
    EXPECT_LT((back - plane).norm(), 1e-8 * (t.norm() + 10e3)) << "trial " << k;
    EXPECT_EQ(plane(0, 2), 0.0);
    EXPECT_EQ(plane(1, 2), 0.0);
    EXPECT_NEAR(mc.yield_function(plane, 0.0), mc.yield_function(back, 0.0), 1e-6 * (t.norm() + 10e3));
    ++regimes[static_cast<int>(r)];
  }
  for (int g = 0; g < 3; ++g) EXPECT_GT(regimes[g], 50) << "regime " << g << " not sampled";
}
