#pragma once
/// Steady rain on an unsaturated column (pipelines/scenes/rainfall-column.prm): the two-phase
/// soil with Gardner's retention, its base drained at the water table, against the closed form
/// of steady infiltration and against the FEM stage's steady seepage of the same column
/// (pipelines/scenes/gardner-column.prm).

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

/// Steady infiltration r into Gardner's soil (k_rel = exp(alpha psi)) above a water table at
/// z = 0: psi(z) = ln[r/K_s + (1 - r/K_s) exp(-alpha z)] / alpha [m] (Srivastava & Yeh 1991).
double gardner_steady_head(double z, double rain_over_k, double alpha);

struct RainfallColumnLevel {
  LevelResult result;         ///< error: max |psi - psi_exact| / |psi_exact(top)|
  double fem_difference = 0;  ///< max |psi - psi_FEM| / |psi_exact(top)| [-]
  double psi_top = 0;         ///< psi of the top row at the end [m]
  double psi_top_exact = 0;   ///< at the top row's height [m]
  /// max |psi(t_end) - psi(t_end - settle_window)| / |psi_exact(top)|: how steady it is [-]
  double steady_change = 0;
  double flow_substeps = 0;  ///< flow sub-steps per mechanical step, mean
  /// The discharge through the drained base at the end over the rain r b on the width b: 1 at
  /// a steady state [-].
  double discharge_ratio = 0;
};

/// The soil of the column: Gardner's (the scene's, with the closed form) or van Genuchten's
/// (g_a = 1 1/m, g_n = 2, g_l = 0.5: the FEM stage is then the only reference).
enum class RainfallSoil { gardner, van_genuchten };

/// Runs level k (dp = 0.25 m / 2^k) against the FEM heads fem_heads (x, y, h per node); for
/// van Genuchten's soil the error is the difference from the FEM stage.
RainfallColumnLevel run_rainfall_column_level(const VerifyOptions& options, int level,
                                              const std::vector<double>& fem_heads,
                                              RainfallSoil soil = RainfallSoil::gardner);

/// The column with its base closed (sph.soil.drained_walls empty), rained on for `time` s from
/// the hydrostatic suction: the water it holds, sum_i theta_i V_i, gains the rain r b t that
/// fell on its width b, since the flow and the walls conserve water.
struct ClosedColumnBalance {
  double gain = 0;  ///< water gained [m3/m]
  double rain = 0;  ///< r b t [m3/m]
};
ClosedColumnBalance run_closed_rainfall_column(const VerifyOptions& options, int level,
                                               double time);

/// The FEM stage's nodal heads (x, y, h per node) of gardner-column.prm at fem.refinements 3,
/// with the soil's retention law.
std::vector<double> rainfall_column_fem_heads(const VerifyOptions& options,
                                              RainfallSoil soil = RainfallSoil::gardner);

}  // namespace geohazard::pipelines
