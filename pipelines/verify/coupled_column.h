#pragma once
/// The FEM K0 column carried into SPH (pipelines/scenes/coupled-k0-column.prm, issue 19): the
/// stages fem, coupling and sph in one run. Closed form: sigma'_v = -rho g (H - y),
/// sigma'_h = K0 sigma'_v, K0 = nu / (1 - nu).

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

struct CoupledColumnLevel {
  LevelResult result;           ///< error: the mapped stress error (target 1 %)
  double mapped_error = 0;      ///< max relative stress error of the mapped particles
  double mass_error = 0;        ///< |particle mass - FEM mass| / FEM mass
  double fem_mass_error = 0;    ///< |FEM mass - rho H W| / (rho H W): the mesh area itself
  /// At rest: max |sigma(t_end) - sigma(0)| / (rho g d) below the top three layers, and the
  /// largest speed over sqrt(g H).
  double drift = 0, speed_ratio = 0;
  double wall_seconds_total = 0;  ///< fem + coupling + sph [s]
};

/// Runs level k (dp = 0.25 m / 2^k, FEM refinements k) of the scene.
CoupledColumnLevel run_coupled_column_level(const VerifyOptions& options, int level);

}  // namespace geohazard::pipelines
