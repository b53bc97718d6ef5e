#pragma once
/// A continuous point source of solute in a uniform flow (pipelines/scenes/point-source.prm):
/// the steady plume against Wilson & Miller (1978), with the source's images in the
/// impermeable walls parallel to the flow.

#include <vector>

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

/// The steady concentration [c_0] at (x, y) [m] from the source at the origin of mass rate M
/// [c_0 m3/s per m] in a medium of porosity n with the pore velocity v [m/s] along x and the
/// dispersion D_L, D_T [m2/s]: M / (2 pi n sqrt(D_L D_T)) exp(v x / (2 D_L)) K0(v r / (2 D_L)),
/// r = sqrt(x^2 + y^2 D_L / D_T), the second term through the scaled K0 so that it neither
/// overflows nor underflows far downstream.
double wilson_miller(double x, double y, double M, double n, double v, double DL, double DT);

struct PointSourceLevel {
  LevelResult result;       ///< error: the L2 error below
  double l2_error = 0;      ///< ||c - c_exact||_2 / ||c_exact||_2 over 2 cm <= x - x_s <= 0.2 m
  double centre_error = 0;  ///< max |c - c_exact| / c_exact on the source's row over the same x
  double c_min = 0;
  double steady_change = 0;         ///< max |c(t) - c(0.9 t)| / max c over the compared region [-]
  double balance_error = 0;         ///< the solute balance, relative to the inflow [-]
  std::vector<double> x, c, exact;  ///< the source's row
};

/// Runs level k (dp = 5 mm / 2^k).
PointSourceLevel run_point_source_level(const VerifyOptions& options, int level);

}  // namespace geohazard::pipelines
