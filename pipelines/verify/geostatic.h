#pragma once
/// K0 column (verification_cases.md): a laterally confined elastic column under gravity.
/// Exact: sigma'_yy = -rho g (H - y), sigma'_xx = sigma'_zz = K0 sigma'_yy with K0 = nu/(1 - nu),
/// sigma'_xy = 0, top settlement rho g H^2 / (2 M), M = E (1 - nu) / ((1 + nu)(1 - 2 nu)).

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

struct K0ColumnLevel {
  int level = 0;
  std::size_t cells = 0;
  std::size_t dofs = 0;
  double wall_seconds = 0;     ///< gravity-loading solve [s]
  double gravity_error = 0;    ///< max |sigma_ij - exact_ij| / (rho g H) at the quadrature points
  double k0_error = 0;         ///< same for the K0 procedure
  /// max |sigma_ij(K0 procedure) - sigma_ij(gravity loading)| / (rho g H) at the same points
  double k0_vs_gravity = 0;
  double settlement_error = 0; ///< |u_top - rho g H^2/(2M)| / (rho g H^2/(2M))
  bool passed = false;
};

/// Runs level k (k global refinements of the 1 x 10 cell column, degree 2).
K0ColumnLevel run_k0_column_level(const VerifyOptions& options, int level);

}  // namespace geohazard::pipelines
