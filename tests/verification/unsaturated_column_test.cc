// The transport module's unsaturated medium (pipelines/verify/unsaturated_column.cc): rain on a
// column over a water table against Gardner's closed forms (the steady and the transient pressure
// head, Srivastava & Yeh 1991) and the front of the solute the rain brings (a flux inlet, van
// Genuchten & Alves 1982), converging with dp, with the water and the solute conserved; and a
// run that restarts from a checkpoint of its wetting goes on from its heads and water content.
#include "pipelines/verify/unsaturated_column.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/scene.h"
#include "pipelines/verify/rainfall_column.h"
#include "sph/sph_stage.h"
#include "tests/verification/verify_test_support.h"

using namespace geohazard;

namespace {

TEST(UnsaturatedColumnClosedForms, HoldTheirStartsTheirEndsAndTheFluxInletsMass) {
  // The transient starts from the steady state of q_A and ends at that of q_B.
  const double alpha = 2, L = 2, n = 0.35, K = 1e-5;
  const pipelines::GardnerInfiltration wetting(alpha, L, 0.1, 0.5, n, K);
  for (const double z : {0.1, 0.7, 1.3, 1.9}) {
    EXPECT_NEAR(wetting.pressure_head(z, 1e-9), pipelines::gardner_steady_head(z, 0.1, alpha), 2e-4)
        << z;
    EXPECT_NEAR(wetting.pressure_head(z, 1e7), pipelines::gardner_steady_head(z, 0.5, alpha), 1e-12)
        << z;
  }
  // At the water table psi = 0; the steady flux q K_s: K (dpsi/dz + 1) = q K_s.
  EXPECT_NEAR(pipelines::gardner_steady_head(0, 0.3, alpha), 0, 1e-15);
  const double z = 0.8, dz = 1e-5;
  const double slope = (pipelines::gardner_steady_head(z + dz, 0.3, alpha) -
                        pipelines::gardner_steady_head(z - dz, 0.3, alpha)) /
                       (2 * dz);
  EXPECT_NEAR(std::exp(alpha * pipelines::gardner_steady_head(z, 0.3, alpha)) * (slope + 1), 0.3,
              1e-8);
  // A flux inlet takes in exactly what the water brings: the integral of c is v t.
  const double v = 2.86e-5, D = 2.9e-7, t = 2e4;
  double mass = 0;
  for (double x = 5e-5; x < 2; x += 1e-4)
    mass += 1e-4 * pipelines::flux_inlet_concentration(x, t, v, D);
  EXPECT_NEAR(mass, v * t, 1e-6);
  EXPECT_LT(pipelines::flux_inlet_concentration(0, t, v, D), 1.0);  // c < 1 at the inlet
}

TEST(UnsaturatedColumn, RainOnAColumnMeetsGardnersClosedFormsAndConservesWaterAndSolute) {
  const auto options = testing_support::verify_options("unsaturated-column");
  const auto coarse = pipelines::run_unsaturated_column_level(options, 0);
  const auto fine = pipelines::run_unsaturated_column_level(options, 1);
  // Measured, of the largest suction: steady 0.27 and 0.12 %, transient 0.18 and 0.09 % (first
  // order: the rain enters the particles within a kernel of the top); the front's L2 error 4.4
  // and 1.2 %.
  EXPECT_LT(fine.steady.error, 0.002);
  EXPECT_LT(fine.steady.error, 0.6 * coarse.steady.error);
  EXPECT_LT(fine.transient.error, 0.002);
  EXPECT_LT(fine.transient.error, 0.7 * coarse.transient.error);
  EXPECT_LT(fine.solute.error, 0.02);
  EXPECT_LT(fine.solute.error, 0.5 * coarse.solute.error);
  for (const auto* l : {&coarse, &fine}) {
    EXPECT_LT(l->water_balance_error, 1e-9);
    EXPECT_LT(l->solute_balance_error, 1e-9);
    EXPECT_GT(l->flow_substeps, 1) << "the wetting front takes hydraulic sub-steps";
  }
}

/// psi(z) of steady infiltration q = r / K_s over a water table at z = 0 in van Genuchten's soil,
/// from dpsi/dz = q / k_rel(psi) - 1 by Runge-Kutta (k_rel of materials/retention.h's form).
double van_genuchten_steady_head(double z, double q, double g_a, double g_n, double g_l) {
  const double m = (g_n - 1) / g_n;
  auto k_rel = [&](double psi) {
    if (psi >= 0) return 1.0;
    const double se = std::pow(1 + std::pow(g_a * -psi, g_n), -m);
    const double k = std::pow(se, g_l) * std::pow(1 - std::pow(1 - std::pow(se, 1 / m), m), 2);
    return std::max(k, 1e-4);
  };
  auto slope = [&](double psi) { return q / k_rel(psi) - 1; };
  const int steps = 20000;
  const double h = z / steps;
  double psi = 0;
  for (int k = 0; k < steps; ++k) {
    const double k1 = slope(psi), k2 = slope(psi + 0.5 * h * k1), k3 = slope(psi + 0.5 * h * k2),
                 k4 = slope(psi + h * k3);
    psi += h * (k1 + 2 * k2 + 2 * k3 + k4) / 6;
  }
  return psi;
}

TEST(UnsaturatedColumn, VanGenuchtensSteadyRainfallMeetsItsIntegratedProfile) {
  // Rain of K / 5 over a 3 m column of van Genuchten's soil (g_a = 2 1/m, g_n = 2, g_l = 0.5):
  // Picard's iterations on k_rel swing between a wet and a dry column, so the steady state is
  // the end of the transient march from the saturated one.
  pipelines::Scene scene(
      std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/rain-solute-column.prm",
      {"sph.dp=0.05", "sph.end_time=1", "sph.transport.retention=van_genuchten",
       "sph.transport.g_a=2", "sph.transport.g_n=2", "output.visual_interval=0"});
  sph::SphStage& stage = *scene.sph_stage();
  stage.set_progress(false);
  const std::string dir = testing::TempDir() + "/unsaturated-van-genuchten";
  std::filesystem::remove_all(dir);
  stage.run(dir);
  const auto& ps = stage.particles();
  double largest = 0, scale = 0;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    const double z = ps.data(sph::Field::position)[2 * i + 1];
    const double exact = van_genuchten_steady_head(z, 0.2, 2, 2, 0.5);
    largest = std::max(largest, std::abs(ps.data(sph::Field::head)[i] - z - exact));
    scale = std::max(scale, std::abs(exact));
  }
  // Measured: 0.27 % of the largest suction (0.316 m).
  EXPECT_LT(largest / scale, 0.006);
}

/// The final heads and water contents of the wetting column (dp = 5 cm), run to end, or
/// restarted from the first checkpoint of a run that wrote them every few steps.
struct Wetting {
  std::vector<double> head, theta;
  long steps = 0;
};

Wetting wetting(const std::string& dir, double end, const std::string& restart = "") {
  pipelines::Scene scene(
      std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/rain-solute-column.prm",
      {"sph.dp=0.05", "sph.end_time=" + std::to_string(end), "sph.transport.g_a=2",
       "sph.transport.k_rel_min=1e-9",
       "sph.transport.heads=-1, -1, 1, 0.00001: head 0; -1, 2.99999, 1, 4: "
       "inflow 0 @ 0, 5e-6 @ 1e-6",
       "output.visual_interval=0", "output.checkpoint_steps=1", "output.checkpoints_kept=100"});
  sph::SphStage& stage = *scene.sph_stage();
  stage.set_progress(false);
  Wetting out;
  out.steps = stage.run(dir, restart).steps;
  const auto& ps = stage.particles();
  for (std::size_t i = 0; i < ps.n_active(); ++i)
    if (ps.kind()[i] == sph::Kind::fluid) {
      out.head.push_back(ps.data(sph::Field::head)[i]);
      out.theta.push_back(ps.data(sph::Field::water_content)[i]);
    }
  return out;
}

TEST(UnsaturatedColumn, ARestartGoesOnFromTheHeadsAndTheWaterContentOfItsCheckpoint) {
  namespace fs = std::filesystem;
  const std::string dir = testing::TempDir() + "/unsaturated-restart";
  fs::remove_all(dir);
  const double end = 20000;
  const Wetting straight = wetting(dir + "/straight", end);
  std::vector<std::string> checkpoints;
  for (const auto& e : fs::directory_iterator(dir + "/straight/state"))
    checkpoints.push_back(e.path().filename().string());
  std::sort(checkpoints.begin(), checkpoints.end());
  ASSERT_GE(checkpoints.size(), 2u);
  fs::copy(dir + "/straight", dir + "/restarted", fs::copy_options::recursive);
  const Wetting restarted =
      wetting(dir + "/restarted", end, dir + "/restarted/state/" + checkpoints.front());
  ASSERT_LT(restarted.steps, straight.steps);
  ASSERT_GE(straight.steps, 3);
  ASSERT_EQ(straight.head.size(), restarted.head.size());
  // The restart takes its first hydraulic sub-step afresh, so it agrees to the Picard
  // tolerance (1e-6 m), not bitwise. A restart that re-solved the steady state of the rain, as
  // the flow's first solve does, would end far from it (the wetting front is still moving).
  for (std::size_t k = 0; k < straight.head.size(); ++k) {
    EXPECT_NEAR(restarted.head[k], straight.head[k], 2e-5) << k;
    EXPECT_NEAR(restarted.theta[k], straight.theta[k], 2e-5) << k;
  }
}

}  // namespace
