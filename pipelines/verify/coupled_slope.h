#pragma once
/// Griffiths & Lane's slope carried from its FEM state into SPH (pipelines/scenes/
/// coupled-slope.prm, issue 19): with its own strength the mapped slope stands; with the strength
/// divided by 1.3 times the FoS it fails and runs out on the rough base.

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

struct CoupledSlopeRun {
  double wall_seconds = 0;  ///< fem + coupling + sph [s]
  long steps = 0;
  std::size_t particles = 0;
  double deposit_runout = 0;   ///< deposit front (2 particles thick) past the toe x = 32 m [m]
  double furthest_runout = 0;  ///< furthest particle past the toe [m]
  double mass_beyond = 0;      ///< mass beyond the deposit front [kg/m]
  double max_displacement = 0; ///< largest particle displacement at the end [m]
  double max_speed = 0;        ///< largest speed at the end [m/s]
  /// At the end against the mapped state (coupling/at_rest.h): largest and median stress drift
  /// relative to |sigma_v| below three spacings [-].
  double drift = 0, median_drift = 0;
  /// Largest f / stress scale of the mapped state in the SPH law (> 0: outside the surface) [-].
  double initial_yield_excess = 0;
  double gravity = 9.81;  ///< sph.gravity of the scene [m/s^2]
};

/// Runs the scene at dp = 1 m / 2^level with the strength divided by factor.
CoupledSlopeRun run_coupled_slope(const VerifyOptions& options, int level, double factor);

}  // namespace geohazard::pipelines
