// The solute transport module (sph/transport.cc) and its dispersion weight
// (sph/dispersion_weight.h) against exact properties: the Ogata-Banks closed form the
// verification compares with, the weight's lattice moments, and the second-order accuracy of
// the dispersion of a full tensor on a manufactured solution.
#include "sph/transport.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "pipelines/verify/henry.h"
#include "pipelines/verify/ogata_banks.h"
#include "pipelines/verify/point_source.h"
#include "sph/dispersion_weight.h"
#include "sph/kernels.h"
#include "tests/unit/lattice_block.h"

using namespace geohazard;
using namespace geohazard::sph;

namespace {

/// A number in full precision (std::to_string keeps six decimals).
std::string full(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

TEST(OgataBanks, ClosedFormMatchesTheTabulatedValues) {
  // verification_cases.md: v = 1e-5 m/s, D = 1e-7 m2/s, t = 1e4 s.
  const double x[] = {0.05, 0.10, 0.15, 0.20}, c[] = {0.9273, 0.5853, 0.1689, 0.0175};
  for (int k = 0; k < 4; ++k)
    EXPECT_NEAR(pipelines::ogata_banks(x[k], 1e4, 1e-5, 1e-7), c[k], 6e-5) << x[k];
}

TEST(OgataBanks, ScaledErrorFunctionIsContinuousAndTheFormFiniteAtLargePeclet) {
  // Both branches of erfcx against scipy.special.erfcx (3, 10, 12.5), and where they meet.
  EXPECT_NEAR(pipelines::erfcx(3.0), 0.17900115118138998, 1e-15);
  EXPECT_NEAR(pipelines::erfcx(10.0) / 0.05614099274382259, 1.0, 1e-7);
  EXPECT_NEAR(pipelines::erfcx(12.5) / 0.04499209900102792, 1.0, 1e-7);
  EXPECT_NEAR(pipelines::erfcx(10 - 1e-9) / pipelines::erfcx(10), 1.0, 1e-7);
  // v x / D = 3e4: exp(v x / D) alone would overflow. At the front x = v t the first term is
  // 1/2 and the second 1/2 erfcx(z) with z = 173.2 (scipy: c = 0.5016286478964467).
  const double c = pipelines::ogata_banks(0.3, 3e4, 1e-5, 1e-10);
  EXPECT_NEAR(c, 0.5016286478964467, 1e-9);
}

TEST(OgataBanks, SorptionSlowsTimeAndDecayReachesItsSteadyProfile) {
  // R: the same front at t / R.
  EXPECT_NEAR(pipelines::ogata_banks(0.07, 2e4, 1e-5, 1e-7, 2.0),
              pipelines::ogata_banks(0.07, 1e4, 1e-5, 1e-7), 1e-12);
  // Decay: the steady state of D c'' - v c' - lambda c = 0, c(0) = 1, is exp(m x) with
  // m = (v - sqrt(v^2 + 4 lambda D)) / (2 D).
  const double v = 1e-5, D = 1e-7, lambda = 1e-4;
  const double m = (v - std::sqrt(v * v + 4 * lambda * D)) / (2 * D);
  for (double x : {0.01, 0.05, 0.1})
    EXPECT_NEAR(pipelines::ogata_banks(x, 1e8, v, D, 1, lambda), std::exp(m * x), 1e-9) << x;
}

/// The lattice second moments of the weight, relative to the isotropic one's: S_xx, S_yy, S_xy.
struct Moments {
  double xx = 0, yy = 0, xy = 0, smallest = 1e300;
};
Moments lattice_moments(const DispersionWeight& w, double a, double theta, double dp,
                        const WendlandC2<2>& kernel) {
  const double eta2 = 0.01 * kernel.h * kernel.h, vx = std::cos(theta), vy = std::sin(theta);
  Moments m;
  double iso = 0;
  for (int i = -4; i <= 4; ++i)
    for (int j = -4; j <= 4; ++j) {
      const double r2 = (i * i + j * j) * dp * dp, r = std::sqrt(r2);
      if ((i == 0 && j == 0) || r >= kernel.support()) continue;
      const double f = -kernel.gradient_factor(r) * r2 / (r2 + eta2);
      const double om = w(a, vx, vy, i * dp / r, j * dp / r);
      m.smallest = std::min(m.smallest, om);
      m.xx += f * om * i * i;
      m.yy += f * om * j * j;
      m.xy += f * om * i * j;
      iso += f * i * i;
    }
  m.xx /= iso;
  m.yy /= iso;
  m.xy /= iso;
  return m;
}

/// The weight calibrated at dp = 0.01 m, h = 1.5 dp.
struct CalibratedWeight {
  double dp = 0.01;
  WendlandC2<2> kernel{1.5 * 0.01};
  DispersionWeight w;
  CalibratedWeight() { w.calibrate(kernel, dp, 0.01 * kernel.h * kernel.h); }
};

TEST(DispersionWeight, IsBrookshawsWhereDispersionIsIsotropic) {
  const CalibratedWeight cw;
  const auto& w = cw.w;
  for (double theta : {0.0, 0.3, 1.7})
    for (double e : {0.0, 0.6, 2.2})
      EXPECT_NEAR(w(1.0, std::cos(theta), std::sin(theta), std::cos(e), std::sin(e)), 1.0, 1e-9);
}

TEST(DispersionWeight, LatticeMomentIsTheDispersionTensorAtAnyOrientation) {
  // Off the table's nodes in ratio and angle: the second moment is I + (a - 1) v v^T.
  const CalibratedWeight cw;
  const auto& [dp, kernel, w] = cw;
  for (double a : {2.5, 7.3, 40.0})
    for (double theta : {0.1, 0.37, 1.0, 2.5}) {
      const Moments m = lattice_moments(w, a, theta, dp, kernel);
      const double vx = std::cos(theta), vy = std::sin(theta);
      EXPECT_NEAR(m.xx, 1 + (a - 1) * vx * vx, 2e-3 * a) << a << " " << theta;
      EXPECT_NEAR(m.yy, 1 + (a - 1) * vy * vy, 2e-3 * a) << a << " " << theta;
      EXPECT_NEAR(m.xy, (a - 1) * vx * vy, 2e-3 * a) << a << " " << theta;
    }
}

TEST(DispersionWeight, IsPositiveForFlowAlongTheLatticeAxesAndDiagonals) {
  // The cases with flow along x (Ogata-Banks, a point source in uniform flow) keep a positive
  // weight up to D_L / D_T = 100; off these directions it stays positive to about a = 5
  // (docs/design.md, "Solute transport").
  const CalibratedWeight cw;
  const auto& [dp, kernel, w] = cw;
  for (double a : {3.0, 10.0, 100.0})
    for (double theta : {0.0, M_PI / 4, M_PI / 2, 3 * M_PI / 4}) {
      EXPECT_GT(lattice_moments(w, a, theta, dp, kernel).smallest, 0.0) << a << " " << theta;
    }
  for (double theta : {0.2, 0.5, 1.1})
    EXPECT_GT(lattice_moments(w, 5.0, theta, dp, kernel).smallest, 0.0);
}

/// The relative max error of the module's rate of c = 1 + sin(k . x) / 2 against the exact
/// (D_h : grad grad c - v . grad c) / R_d, over the particles with a full support, on a block of
/// n x n particles 0.1 m wide.
double manufactured_rate_error(int n, double alpha_L = 10, double alpha_T = 1) {
  const double L = 0.1, dp = L / n;
  Environment env;
  env.dim = 2;
  env.dp = dp;
  env.h = 1.5 * dp;
  // Flow at 30 degrees: v = 1e-5 m/s, alpha_L = 10 m, alpha_T = 1 m (D_L / D_T = 10, a full
  // tensor in the lattice's axes); the dispersion outweighs the advection by 10^3.
  const double n_por = 0.35, v = 1e-5, phi = M_PI / 6, R = 1.5;
  const double qx = n_por * v * std::cos(phi), qy = n_por * v * std::sin(phi);
  const auto prm = fixtures::module_parameters<TransportModule>(
      {{"sph.transport.porosity", "0.35"},
       {"sph.transport.longitudinal_dispersivity", full(alpha_L)},
       {"sph.transport.transverse_dispersivity", full(alpha_T)},
       {"sph.transport.molecular_diffusion", "0"},
       {"sph.transport.bulk_density", "1600"},
       {"sph.transport.distribution_coefficient", full(0.5 * 0.35 / 1600)},
       {"sph.transport.darcy_flux", full(qx) + ", " + full(qy)}},
      "manufactured.prm");
  TransportModule module(prm, env);
  auto block = fixtures::make_lattice_block(env, module.fields(), n, 1000 * dp * dp, 1000,
                                            {-0.01, -0.01, 0}, {L + 0.01, L + 0.01, 0});
  module.initialize(block.ps);
  const double kx = 2 * M_PI / L, ky = M_PI / L;
  const double* x = block.ps.data(Field::position);
  double* c = block.ps.data(Field::concentration);
  for (std::size_t i = 0; i < block.ps.size(); ++i)
    c[i] = 1 + 0.5 * std::sin(kx * x[2 * i] + ky * x[2 * i + 1]);
  const std::vector<double> before(c, c + block.ps.size());
  module.interact(block.ps, block.neighbours);
  const double dt = 1e-4 * module.stable_time_step(block.ps);
  module.update_configuration(block.ps, dt);
  // D_h in the lattice's axes.
  const double DL = alpha_L * v, DT = alpha_T * v, ex = std::cos(phi), ey = std::sin(phi);
  const double Dxx = DT + (DL - DT) * ex * ex, Dyy = DT + (DL - DT) * ey * ey,
               Dxy = (DL - DT) * ex * ey;
  const double kDk = Dxx * kx * kx + Dyy * ky * ky + 2 * Dxy * kx * ky;
  const double vk = v * (ex * kx + ey * ky);
  double worst = 0, scale = 0;
  for (std::size_t i = 0; i < block.ps.size(); ++i) {
    if (!block.interior(i, 6)) continue;
    const double s = kx * x[2 * i] + ky * x[2 * i + 1];
    const double exact = (-0.5 * kDk * std::sin(s) - 0.5 * vk * std::cos(s)) / R;
    worst = std::max(worst, std::abs((c[i] - before[i]) / dt - exact));
    scale = std::max(scale, std::abs(exact));
  }
  return worst / scale;
}

TEST(Transport, DispersionOfAFullTensorConvergesAtSecondOrder) {
  // Measured: 0.79 %, 0.20 %, 0.050 % (D_L / D_T = 10); 0.52, 0.14, 0.040 % isotropic.
  for (double alpha_L : {1.0, 10.0}) {
    const double e1 = manufactured_rate_error(40, alpha_L, 1),
                 e2 = manufactured_rate_error(80, alpha_L, 1),
                 e3 = manufactured_rate_error(160, alpha_L, 1);
    EXPECT_GT(std::log2(e1 / e2), 1.8) << alpha_L << ": " << e1 << " " << e2;
    EXPECT_GT(std::log2(e2 / e3), 1.8) << alpha_L << ": " << e2 << " " << e3;
    EXPECT_LT(e3, 1e-3) << alpha_L;
  }
}

TEST(HenryReference, ConvergesInTruncationAndHoldsItsBoundaryConditions) {
  // Henry's a = 0.264, b = 0.1, xi = 2 (verification_cases.md).
  const auto coarse = pipelines::henry_reference(0.264, 0.1, 2, 12, 24);
  const auto fine = pipelines::henry_reference(0.264, 0.1, 2, 16, 32);
  EXPECT_LE(fine.newton_iterations, 10);
  // The 0.5 isochlor's toe on the base: 1.3759 d from the inland face (0.6241 d from the sea) at
  // 16 x 33 modes; 12 x 25 modes move it by 3e-4 d.
  EXPECT_NEAR(coarse.isochlor(0.5, 0), fine.isochlor(0.5, 0), 1e-3);
  EXPECT_GT(2 - fine.isochlor(0.5, 0), 0.55);
  EXPECT_LT(2 - fine.isochlor(0.5, 0), 0.70);
  for (double y : {0.0, 0.3, 0.8, 1.0}) {
    EXPECT_NEAR(fine.concentration(0, y), 0.0, 1e-12);
    EXPECT_NEAR(fine.concentration(2, y), 1.0, 1e-12);
  }
  // The wedge: salt at the sea's base, the isochlors leaning towards the sea upwards.
  EXPECT_LT(fine.isochlor(0.5, 0), fine.isochlor(0.5, 0.5));
  EXPECT_LT(fine.isochlor(0.25, 0), fine.isochlor(0.5, 0));
  EXPECT_LT(fine.isochlor(0.5, 0), fine.isochlor(0.75, 0));
}

TEST(WilsonMiller, SolvesTheSteadyAdvectionDispersionEquation) {
  // D_L c_xx + D_T c_yy - v c_x = 0 away from the source, by central differences.
  const double M = 1e-7, n = 0.35, v = 1e-5, DL = 1e-7, DT = 1e-8, h = 1e-4;
  auto c = [&](double x, double y) { return pipelines::wilson_miller(x, y, M, n, v, DL, DT); };
  for (const auto& [x, y] :
       {std::pair{0.05, 0.002}, std::pair{0.1, -0.005}, std::pair{-0.01, 0.001}}) {
    const double cxx = (c(x + h, y) - 2 * c(x, y) + c(x - h, y)) / (h * h);
    const double cyy = (c(x, y + h) - 2 * c(x, y) + c(x, y - h)) / (h * h);
    const double cx = (c(x + h, y) - c(x - h, y)) / (2 * h);
    const double scale = v * std::abs(cx) + DL * std::abs(cxx) + DT * std::abs(cyy);
    EXPECT_LT(std::abs(DL * cxx + DT * cyy - v * cx), 1e-3 * scale) << x << " " << y;
  }
  // The mass rate: the advective and dispersive flux n (v c - D_L c_x) through a section
  // downstream carries M (the dispersive part is D_L / (2 v x) of it: 2.5 % at x = 0.2 m).
  double flux = 0;
  const double dy = 1e-5;
  for (double y = -0.2; y < 0.2; y += dy) {  // 10 plume widths sqrt(2 D_T x / v) each side
    const double ym = y + 0.5 * dy;
    const double cx = (c(0.2 + h, ym) - c(0.2 - h, ym)) / (2 * h);
    flux += n * (v * c(0.2, ym) - DL * cx) * dy;
  }
  EXPECT_NEAR(flux / M, 1.0, 1e-3);
  // The asymptotic branch meets K0 at v r / (2 D_L) = 50 (x = 1 m).
  EXPECT_NEAR(pipelines::wilson_miller(1.0 - 1e-9, 0, M, n, v, DL, DT) /
                  pipelines::wilson_miller(1.0 + 1e-9, 0, M, n, v, DL, DT),
              1.0, 1e-6);
}

}  // namespace
