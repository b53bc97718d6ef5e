#pragma once
/// Factor of safety by strength reduction (Griffiths & Lane 1999; Dawson, Roth & Drescher 1999):
/// the effective strength of every plastic material is divided by a trial factor F,
///   c'_F = c' / F,   tan(phi'_F) = tan(phi') / F,
/// and gravity is applied anew; the smallest F at which the slope collapses is the factor of
/// safety. A trial has failed when the loading does not converge, or when it converges into a
/// mechanism: the displacement jumps, i.e. the current stiffness parameter of its last
/// increment, S_p = (|du_1| / dlambda_1) / (|du_k| / dlambda_k) (Bergan et al. 1978), is below
/// min_stiffness_ratio. Near the limit load Newton can still converge on an increment that
/// moves the slope by metres; counting that as stable puts the FoS on the far side of the
/// collapse. F is bracketed (1, then doubling up or halving down) and bisected until the
/// bracket [F_stable, F_failed] is narrower than the tolerance. The search is independent of
/// the FEM: try_factor runs one loading.

#include <functional>
#include <vector>

#include "fem_init/settings.h"

namespace geohazard::fem_init {

/// One trial of the search.
struct StrengthReductionTrial {
  double factor = 1;            ///< F [-]
  bool converged = false;       ///< gravity fully applied with the reduced strength
  bool stable = false;          ///< converged without a displacement jump (set by the search)
  double load_fraction = 0;     ///< share of gravity carried [-]
  unsigned increments = 0;      ///< converged load increments
  unsigned iterations = 0;      ///< Newton iterations
  unsigned step_cuts = 0;       ///< halvings of load increments
  unsigned cycles = 0;          ///< increments given up on a residual cycle
  double max_displacement = 0;  ///< max nodal |u_i| of the last converged state [m]
  double yielding_share = 0;    ///< share of quadrature points yielding at the end [-]
  double stiffness_ratio = 1;   ///< current stiffness parameter S_p at the end [-]
  double seconds = 0;           ///< wall time of the trial [s]
};

struct FactorOfSafety {
  double value = 0;           ///< FoS: the middle of the final bracket [-]
  double stable_factor = 0;   ///< largest F found stable [-] (0: none)
  double failed_factor = 0;   ///< smallest F found to fail [-] (0: none)
  bool bracketed = false;     ///< false: stable at max_factor, or failing at the smallest F
  std::vector<StrengthReductionTrial> trials;  ///< in the order they ran
};

/// The verdict on one loading: stable when it converged without a displacement jump (its
/// current stiffness parameter at or above settings.min_stiffness_ratio).
inline bool is_stable(const StrengthReductionTrial& t, const FactorOfSafetySettings& settings) {
  return t.converged && t.stiffness_ratio >= settings.min_stiffness_ratio;
}

/// Searches F; try_factor(F) must fill every field but factor, stable and seconds.
FactorOfSafety find_factor_of_safety(
    const FactorOfSafetySettings& settings,
    const std::function<StrengthReductionTrial(double factor)>& try_factor);

}  // namespace geohazard::fem_init
