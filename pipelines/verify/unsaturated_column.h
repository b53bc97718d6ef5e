#pragma once
/// The transport module's unsaturated medium on a column over a water table under rain
/// (pipelines/scenes/rain-solute-column.prm), against three closed forms of Gardner's soil
/// (S_e = k_rel = exp(alpha psi), theta = theta_r + (theta_s - theta_r) S_e), in which the
/// Kirchhoff transform makes Richards' equation linear:
/// - steady: exp(alpha psi) = q + (1 - q) exp(-alpha z), q = r / K_s (Srivastava & Yeh 1991;
///   gardner_steady_head of pipelines/verify/rainfall_column.h, the soil's case);
/// - transient: the rain changes from q_A K_s to q_B K_s at t = 0 on a column of height L, with
///   z* = alpha z, t* = alpha K_s t / (theta_s - theta_r), L* = alpha L,
///     K / K_s = q_B - (q_B - 1) e^(-z*) - 4 (q_B - q_A) e^((L* - z*) / 2) e^(-t* / 4)
///               sum_n sin(lambda_n z*) sin(lambda_n L*) e^(-lambda_n^2 t*)
///                     / (1 + L* / 2 + 2 lambda_n^2 L*),
///   lambda_n the positive roots of tan(lambda L*) + 2 lambda = 0 (Srivastava & Yeh 1991);
/// - a solute brought by the rain through the upper column, where the steady flow is uniform
///   (theta = theta_s q, v = r / theta): the front of a flux (third-type) inlet, van Genuchten &
///   Alves (1982), since rain brings its solute with its water.

#include <vector>

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

/// Srivastava & Yeh's transient infiltration into Gardner's soil (the header's form).
class GardnerInfiltration {
 public:
  GardnerInfiltration(double alpha, double height, double q_a, double q_b, double capacity,
                      double K_s, int terms = 400);
  /// psi [m] at height z [m] and time t [s] after the change of the rain.
  double pressure_head(double z, double t) const;

 private:
  double alpha_, L_, q_a_, q_b_, tau_;  ///< tau_ = alpha K_s / (theta_s - theta_r) [1/s]
  std::vector<double> lambda_;
};

/// c / c_0 of a flux inlet at depth x [m] and time t [s], pore velocity v [m/s], dispersion D
/// [m2/s]: (1/2) erfc(a) + sqrt(v^2 t / (pi D)) e^(-a^2) - (1/2)(1 + v x / D + v^2 t / D)
/// e^(v x / D) erfc(b), a, b = (x -+ v t) / (2 sqrt(D t)).
double flux_inlet_concentration(double x, double t, double v, double D);

struct UnsaturatedColumnLevel {
  LevelResult steady;               ///< error: max |psi - exact| / max |exact|
  LevelResult transient;            ///< the same at t* = 1/2 after the rain starts on a dry column
  LevelResult solute;               ///< error: L2 of c - exact over the upper half / L2 of exact
  double water_balance_error = 0;   ///< transient: |change of water - (in - out)| / in
  double solute_balance_error = 0;  ///< solute: |change of solute - (in - out)| / in
  int flow_substeps = 0;            ///< transient: the most hydraulic sub-steps of a step
  long picard_iterations = 0;       ///< transient: the most of a hydraulic sub-step
};

/// Level k: dp = 5 cm / 2^k.
UnsaturatedColumnLevel run_unsaturated_column_level(const VerifyOptions& options, int level);

}  // namespace geohazard::pipelines
