#pragma once
/// Granular column collapse in two dimensions (pipelines/scenes/column-collapse.prm): a
/// cohesionless column L0 = 0.1 m long and H0 = a L0 high collapses from a wall onto a rough
/// base. Its deposit is compared with the quasi-2D experiments of Lube, Huppert, Sparks &
/// Freundt (2005, Phys. Rev. E 72, 041301), in the form consolidated by Lagree, Staron & Popinet
/// (2011, J. Fluid Mech. 686, 378, eqs. 3.1-3.2):
///   run-out      (L_inf - L0) / L0 = 1.2 a         for a < 2.3,  1.9 a^(2/3) above;
///   final height  H_inf / L0       = a (top intact) for a < 1.15, a^(2/5) above.
/// The run-out is measured two ways (issue 23): the deposit front, where the deposit is still at
/// least two particles thick, and the furthest particle, with the mass beyond the deposit front,
/// so that a thin sheet running ahead can never pass for the run-out.

#include <string>
#include <vector>

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

constexpr double column_length = 0.1;  ///< L0 [m]
/// Aspect ratios a = H0 / L0 of the case.
inline const std::vector<double> column_aspects = {0.5, 1.0, 2.0, 4.0};
/// Targets, stated before the runs (docs/verification.md, "Granular column collapse"): the
/// run-out within 20 % and the wall height within 10 % of the fits, either way; the deposit
/// front and the furthest particle change by less than 5 % from the second to the third
/// resolution; a column with a <= 0.7 keeps its top (wall height within 3 % of H0).
constexpr double column_runout_target = 0.20;
constexpr double column_height_target = 0.10;
constexpr double column_convergence_target = 0.05;
constexpr double column_top_target = 0.03;

/// Lube et al. (2005): (L_inf - L0) / L0 of a column of aspect ratio a.
double lube_runout(double a);
/// Lube et al. (2005): H_inf / L0 of a column of aspect ratio a.
double lube_height(double a);

struct ColumnCollapseRun {
  LevelResult result;         ///< error: the larger of |runout_error| and |height_error|
  double aspect = 0;          ///< a = H0 / L0
  double initial_height = 0;  ///< H0 of the particle column (whole layers of dp) [m]
  double runout = 0;          ///< (L_inf - L0) / L0, L_inf the deposit front plus dp/2
  double furthest = 0;        ///< (x_max + dp/2 - L0) / L0 of the furthest particle
  double mass_beyond = 0;     ///< fraction of the mass beyond the deposit front
  double wall_height = 0;  ///< H_inf / L0: the highest particle plus dp/2 within 2 dp of the wall
  double volume = 0;       ///< sum of m / rho over the soil at the end [m2] (L0 H0 at the start)
  double runout_error = 0, height_error = 0;  ///< signed, relative to the fits
  double end_time = 0;                        ///< simulated time at the end of the run [s]
  double max_speed = 0;                       ///< largest particle speed at the end [m/s]
  double gravity = 0;                         ///< g of the scene [m/s2]
  std::string termination;                    ///< how the run ended (at rest, end_time)
  std::size_t lost = 0;                       ///< particles that left the tank
};

/// Runs the column of aspect ratio a at level k (dp = L0 / (10 2^k)) with overrides, from the
/// scene pipelines/scenes/<scene>.prm (column-collapse, or column-collapse-mu-i with the mu(I)
/// rheology).
ColumnCollapseRun run_column_collapse(const VerifyOptions& options, double a, int level,
                                      const std::vector<std::string>& overrides = {},
                                      const std::string& scene = "column-collapse");

}  // namespace geohazard::pipelines
