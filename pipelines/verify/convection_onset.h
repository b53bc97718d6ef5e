#pragma once
/// The onset of density-driven convection in a porous layer (Horton & Rogers 1945, Lapwood
/// 1948; pipelines/scenes/convection-onset.prm): heavy water over light in a square box
/// H x H, impermeable on every side, c = c_0 at the top and 0 at the bottom. From the
/// conduction profile c = z / H with a small perturbation of the box's first mode,
/// c' = eps cos(pi x / H) sin(pi z / H), the perturbation grows or decays at the linear-stability
/// rate sigma = (D / H^2) (Ra / 2 - 2 pi^2), Ra = K beta H / (n D). A check of the density
/// coupling of the flow and the transport together against a closed form.

#include <vector>

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

/// The linear growth rate [1/s] of the box's first mode: (D / H^2) (Ra / 2 - 2 pi^2).
double convection_growth_rate(double rayleigh, double D, double H);

struct ConvectionOnsetLevel {
  LevelResult result;       ///< error: |sigma - sigma_exact| H^2 / D / (2 pi^2), see below
  double rayleigh = 0;      ///< Ra of the run
  double sigma = 0;         ///< measured growth rate [1/s] (a least-squares fit of ln A over t)
  double sigma_exact = 0;   ///< [1/s]
  double fit_residual = 0;  ///< largest |ln A - fit| over the fitted window (a clean exponential)
  double c_min = 0, c_max = 0;
  double balance_error = 0;  ///< the solute balance, relative to the solute in the box [-]
};

/// Runs level k (dp = H / 20 / 2^k) at Ra = factor x 4 pi^2. The error is relative to the
/// rate's scale 2 pi^2 D / H^2 (the diffusive decay of the mode), so that it is finite at
/// every Ra, also near the threshold.
ConvectionOnsetLevel run_convection_onset_level(const VerifyOptions& options, int level,
                                                double factor);

}  // namespace geohazard::pipelines
