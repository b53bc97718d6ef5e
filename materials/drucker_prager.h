#pragma once
/// Drucker-Prager elasto-plasticity with non-associated flow, a tension cut-off and strain
/// softening, integrated by an implicit return mapping (backward Euler, closest point in the
/// energy norm on the cone, return to the apex where the cone has no closest point).
///
///   f = alpha_phi I1 + sqrt(J2) - k_c            (tension positive, I1 = tr sigma)
///   g = alpha_psi I1 + sqrt(J2)                   (plastic potential)
///
/// Matches to Mohr-Coulomb (c', phi'), each with D = the named denominator:
///   plane_strain: alpha_phi = tan phi / sqrt(9 + 12 tan^2 phi), k_c = 3 c / sqrt(9 + 12 tan^2 phi)
///                 (Bui et al. 2008, eq. 22; exact MC strength in plane strain at psi = phi)
///   outer (compression cone): alpha_phi = 2 sin phi / (sqrt 3 (3 - sin phi)),
///                 k_c = 6 c cos phi / (sqrt 3 (3 - sin phi))
///   inner (extension cone):   alpha_phi = 2 sin phi / (sqrt 3 (3 + sin phi)),
///                 k_c = 6 c cos phi / (sqrt 3 (3 + sin phi))
/// alpha_psi follows the same match with psi. The tension cut-off caps the mean stress at
/// I1 / 3 <= sigma_t (below the apex I1 = k_c / (3 alpha_phi)); a state beyond it is returned
/// to the cut-off plane (tension cracking: the deviator is kept if it is admissible there,
/// scaled onto the cone at the cut-off otherwise).
/// Internal variable: eps_p = integral of sqrt(2/3 de^p : de^p), the accumulated deviatoric
/// plastic strain.

#include "materials/elastic.h"
#include "materials/strength.h"

namespace geohazard::materials {

enum class DruckerPragerMatch { plane_strain, outer, inner };

/// The state carried per material point.
struct PlasticState {
  Tensor2 stress = Tensor2::Zero();  ///< effective stress sigma' [Pa], tension positive
  double eps_p = 0;                  ///< accumulated deviatoric plastic strain [-]
  double eps_pv = 0;                 ///< accumulated volumetric plastic strain tr(eps^p) [-]
};

/// What one update did.
enum class Regime { elastic, surface, apex, tension };

class DruckerPrager {
 public:
  DruckerPrager(const Elasticity& elasticity, const Strength& strength, DruckerPragerMatch match);

  /// Advances the state by the total strain increment d_eps and the spin increment d_spin
  /// (W dt, see rotate_by_spin): Jaumann rotation of the stress, elastic predictor, return
  /// mapping. With tangent != nullptr also writes the consistent (algorithmic) tangent.
  Regime update(PlasticState& state, const Tensor2& d_eps, const Tensor2& d_spin,
                Tangent* tangent = nullptr) const;

  /// f(sigma, eps_p) [Pa]; <= 0 admissible.
  double yield_function(const Tensor2& sigma, double eps_p) const;
  /// Friction and cohesion coefficients of the cone at eps_p.
  double alpha_phi(double eps_p) const;
  double k_c(double eps_p) const;
  double alpha_psi() const { return alpha_psi_; }
  /// Mean-stress cap I1/3 of the tension cut-off at eps_p [Pa].
  double tension_limit(double eps_p) const;
  const Elasticity& elasticity() const { return el_; }
  const Strength& strength() const { return st_; }
  DruckerPragerMatch match() const { return match_; }

  /// Return of a trial stress with the strength frozen at eps_p (see return_mapping.h): the
  /// smooth cone (radial in the deviatoric plane, along the potential g), the apex, or the
  /// tension cut-off plane and its corner circle.
  Regime frozen_return(const Tensor2& trial, double eps_p, Tensor2& stress) const;

  /// The (alpha, k) of a match for friction angle given as tan(phi) and cohesion c.
  static void coefficients(DruckerPragerMatch match, double tan_phi, double c, double& alpha,
                           double& k);

 private:
  Elasticity el_;
  Strength st_;
  /// tan(phi'(eps_p)), with the tangents of the peak and residual angles taken once.
  double tan_phi(double eps_p) const
  {
    return tan_phi0_ + (tan_phir_ - tan_phi0_) * st_.residual_fraction(eps_p);
  }

  DruckerPragerMatch match_;
  double alpha_psi_;
  double tan_phi0_, tan_phir_;  ///< tan(phi'_0), tan(phi'_r) [-]
};

}  // namespace geohazard::materials
