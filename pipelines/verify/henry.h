#pragma once
/// The Henry (1964) problem (pipelines/scenes/henry.prm): the steady saltwater wedge in a
/// confined coastal aquifer, in the transport module with the density-dependent flow, against
/// the semi-analytical Fourier-Galerkin solution (Henry 1964, as revised by Segol 1994), which
/// henry_reference() computes by Newton's method on the Galerkin equations.

#include <vector>

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

/// The Fourier-Galerkin solution in Henry's dimensionless variables: x from the inland face
/// (0) to the sea (xi = L / d), y from the base (0) to the top (1), the stream function
/// psi = y + sum_{m=1..M, n=0..N} A_mn sin(m pi y) cos(n pi x / xi) (the inflow normalised to
/// 1) and the concentration C = x / xi + sum_{r=0..M, s=1..N} B_rs cos(r pi y) sin(s pi x / xi)
/// of
///   lap psi = (1 / a) dC/dx,   b lap C = psi_y C_x - psi_x C_y,
/// a = Q / (K d (rho_s - rho_0) / rho_0), b = n D / Q, psi = 0 on the base and 1 on the top,
/// psi_x = 0 on both faces, C = 0 inland and 1 at the sea, C_y = 0 on the base and the top.
struct HenryReference {
  int M = 0, N = 0;
  double a = 0, b = 0, xi = 2;
  std::vector<double> A, B;
  int newton_iterations = 0;
  double residual = 0;  ///< max |Galerkin residual| at the end
  /// C at (x, y) in units of the depth d.
  double concentration(double x, double y) const;
  /// The x (in units of d) where C(x, y) first reaches level from the inland side, NaN if it
  /// does not.
  double isochlor(double level, double y) const;
};

/// Solves the Galerkin equations with M sine modes of psi in y (M + 1 cosine modes of C) and
/// N + 1 modes in x (N of C); throws std::runtime_error when Newton's method does not converge.
HenryReference henry_reference(double a, double b, double xi, int M, int N);

struct HenryLevel {
  LevelResult result;  ///< error: the toe's error below
  /// The 0.5 isochlor's toe on the base, from the sea face [m]: SPH (its base row) and the
  /// reference.
  double toe = 0, toe_reference = 0;
  double toe_error = 0;  ///< |toe - toe_reference| / toe_reference [-]
  /// max |x - x_reference| over the rows of particles of the 0.25, 0.5 and 0.75 isochlors,
  /// relative to the reference toe distance [-].
  double isochlor_error[3] = {0, 0, 0};
  double c_min = 0, c_max = 0;
  double steady_change = 0;  ///< the toe's change over the last tenth of the run / the toe [-]
  double balance_error = 0;  ///< the solute balance, relative to the inflow [-]
  std::vector<double> row_y, sph_x[3], ref_x[3];  ///< the isochlors along the rows [m]
};

/// Runs level k (dp = 0.1 m / 2^k) of henry.prm (variant: Henry's c = 1 over the sea face, or
/// open: inflow at c = 1, outflow at the resident c) against the reference.
HenryLevel run_henry_level(const VerifyOptions& options, int level, bool open_sea,
                           const HenryReference& reference);

/// The transient wedge: the Henry aquifer with the inland face at a head instead of an inflow,
/// run to its steady state from fresh water at the head H_A (1.036 m) and at H_B (1.030 m),
/// then in one run with the head as a time series: H_A to that time, lowered to H_B for twice
/// that time and raised back to H_A for as long. Lowering the inland head lets the wedge
/// intrude; raising it pushes it back, each to the steady state of its head.
struct WedgeLevel {
  double dp = 0;
  double head_a = 0, head_b = 0;              ///< the inland heads H_A, H_B [m]
  double toe_a = 0, toe_b = 0;                ///< steady toes from rest, from the sea [m]
  double toe_a_from_b = 0, toe_b_from_a = 0;  ///< reached after the change of head [m]
  double c_error_b = 0, c_error_a = 0;        ///< max |c after the change - c from rest| [-]
  double wall_seconds = 0;
  std::size_t particles = 0;
};
WedgeLevel run_wedge_level(const VerifyOptions& options, int level);

}  // namespace geohazard::pipelines
