#pragma once
/// Terzaghi's consolidation (pipelines/scenes/terzaghi.prm): a saturated elastic column loaded
/// on its drained top at t = 0, the two-phase mixture of sph.soil.pore_pressure = consolidating.
/// The excess pore pressure against Terzaghi's series, and the degree of consolidation U(T_v)
/// from the pore pressure and from the settlement; and the same column at rest, unloaded.

#include <vector>

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

/// u_e / u0 at depth z below the drained top of a layer of drainage length H (zeta = z / H) at
/// T_v: sum_m (2 / M) sin(M zeta) exp(-M^2 T_v), M = pi (2m + 1) / 2, summed until the terms
/// fall below 1e-12.
double terzaghi_excess(double zeta, double tv);
/// U(T_v) = 1 - sum_m (2 / M^2) exp(-M^2 T_v).
double terzaghi_degree(double tv);

struct TerzaghiLevel {
  LevelResult result;  ///< error: the largest of the U and isochrone errors over the T_v
  std::vector<double> tv;          ///< T_v of the observations
  std::vector<double> u_pore;      ///< U from the excess pore pressure, 1 - mean(u_e) / u0
  std::vector<double> u_settlement;  ///< U from the settlement of the top, s / s_final
  std::vector<double> u_exact;     ///< terzaghi_degree(T_v)
  /// u_e / u0 at z / H = 0.25, 0.5, 0.75, 1 (the rows' means, interpolated), per T_v.
  std::vector<std::vector<double>> isochrone;
  double degree_error = 0;     ///< max |U_pore - U| / U over the T_v [-]
  double settlement_error = 0; ///< max |U_settlement - U| / U over the T_v [-]
  double isochrone_error = 0;  ///< max |u_e / u0 - series| at the four depths over the T_v [-]
  double u0 = 0;               ///< undrained excess pore pressure q K_f / (M + K_f) [Pa]
  double dt = 0;               ///< mechanical time step, mean [s]
  double flow_substeps = 0;    ///< flow sub-steps per mechanical step, mean
  double flow_substeps_max = 0;
};

/// Runs level k (dp = 0.04 m / 2^k).
TerzaghiLevel run_terzaghi_level(const VerifyOptions& options, int level);

/// The consolidated column under the scene's load, its top impermeable and its base a drained
/// wall (sph.soil.drained_walls with the head as a time series): at t1 the base's head is raised
/// by dH (a reservoir rising under the layer). The rise of u follows Terzaghi's series with the
/// drained boundary at the base: u - u_hydrostatic = gamma_w dH (1 - sum (2/M) sin(M z / H)
/// exp(-M^2 T_v)), z the height above the base, T_v = c_v (t - t1) / H^2, measured from each
/// particle's u just before t1; its mean over the column is U(T_v).
struct HeadRiseLevel {
  LevelResult result;  ///< error: the larger of the U and isochrone errors over the T_v
  double rise = 0;     ///< dH [m]
  std::vector<double> tv, degree, degree_exact;  ///< mean rise / (gamma_w dH) against U(T_v)
  double degree_error = 0;                       ///< max |mean - U| / U [-]
  double isochrone_error = 0;  ///< max over the rows and T_v of |rise / (gamma_w dH) - series|
  /// max over the rows of |u - u_hydrostatic| / (gamma_w dH) just before t1: the drift of the
  /// column's settling on the SPH lattice, from which the rise is measured.
  double before = 0;
};
HeadRiseLevel run_head_rise_level(const VerifyOptions& options, int level);

/// The same column unloaded, saturated with the water table at its drained top, left at rest
/// for 0.5 s: the effective stress is the buoyant weight, sigma'_v = -gamma' z, and u stays
/// hydrostatic, gamma_w z (no flow).
struct SaturatedColumnLevel {
  LevelResult result;       ///< error: the larger of the two below
  double stress_error = 0;  ///< max |sigma'_v - gamma' z| / (gamma_sat z), z >= 3 dp [-]
  double buoyant_error = 0; ///< the same / (gamma' z) [-]
  double pore_error = 0;    ///< max |u - gamma_w z| / (gamma_w H), every particle [-]
  double max_speed = 0;     ///< at the end [m/s]
};

/// Runs level k (dp = 0.04 m / 2^k).
SaturatedColumnLevel run_saturated_column_level(const VerifyOptions& options, int level);

/// The loaded column under a pond: its drained top holds the pond's pressure, u_s = q
/// (sph.soil.surface_pore_pressure, with the pond's weight q as surface_pressure), from the
/// undrained state at t = 0+ to T_v = 3. The excess pore pressure rises from u0 to u_s at every
/// depth, and the effective stress returns to the buoyant weight: a pond changes no effective
/// stress once the flow has settled.
struct PondColumnLevel {
  LevelResult result;       ///< error: the larger of the two below
  double pond_error = 0;    ///< max |u - gamma_w z - u_s| / u_s, every particle [-]
  double stress_error = 0;  ///< max |sigma'_v - gamma' z| / (gamma_sat z), z >= 3 dp [-]
  double u0 = 0;            ///< the undrained excess at t = 0+ [Pa]
  double u_s = 0;           ///< the pond's pressure [Pa]
};

/// Runs level k (dp = 0.04 m / 2^k).
PondColumnLevel run_pond_column_level(const VerifyOptions& options, int level);

/// The pond column with the pond as a water body: whole rows of water particles of depth h_w
/// over the column (as near the scene's q as dp allows), whose weight is the load and whose
/// pressure the drained top takes (the water:soil interaction), in place of
/// sph.soil.surface_pressure and surface_pore_pressure. The same closed form with
/// u_s = rho_w g h_w, and the water at rest.
struct FreeWaterColumnLevel {
  LevelResult result;         ///< error: the largest of own_pond_error, stress_error, water_error
  double own_pond_error = 0;  ///< max |u - gamma_w z - p_b| / p_b, every soil particle [-]
  double pond_error = 0;      ///< max |u - gamma_w z - q| / q, every soil particle [-]
  /// max |sigma'_v + gamma' z| / (q + gamma_sat z), z >= 3 dp [-]
  double stress_error = 0;
  double plain_stress_error = 0;  ///< the same / (gamma_sat z) [-]
  double water_error = 0;         ///< max |p - rho_w g d| / q, water below its top two layers [-]
  double u0 = 0;                  ///< the undrained excess at t = 0+ [Pa]
  double u_s = 0;                 ///< the water's weight on the soil, q = rho_w g h_w [Pa]
  double p_bottom = 0;            ///< the water's pressure on the soil p_b (its bottom row) [Pa]
  double h_w = 0;                 ///< the water's depth [m]
  long wet_surface = 0;           ///< drained surface particles under the water, at the end
};

/// Runs level k (dp = 0.04 m / 2^k).
FreeWaterColumnLevel run_free_water_column_level(const VerifyOptions& options, int level);

/// A consolidating soil with a sloping surface (0.6 to 0.3 m over 1 m) under still water to
/// z_w = 1 m: the drained surface takes the water's pressure, which varies along it, and the
/// settled pore pressure is hydrostatic from z_w everywhere in the soil.
struct SubmergedSlopeLevel {
  LevelResult result;     ///< error: head_error
  double head_error = 0;  ///< max |u / gamma_w + y - z_w| / z_w over the soil at the end [-]
  long wet_surface = 0;   ///< drained surface particles under the water, at the end
  double end_time = 0;    ///< [s]
};

/// Runs level k (dp = 0.04 m / 2^k).
SubmergedSlopeLevel run_submerged_slope_level(const VerifyOptions& options, int level);

}  // namespace geohazard::pipelines
