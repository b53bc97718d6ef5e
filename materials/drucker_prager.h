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

/// Rate-dependent friction of dense granular flow, the mu(I) rheology (GDR MiDi 2004; Jop,
/// Forterre & Pouliquen 2006), as a viscoplastic cone (the elasto-plastic mu(I) of Dunatunga &
/// Kamrin 2015). The cone's friction rises with the inertial number of the plastic flow,
///   I = gamma_p_dot d / sqrt(p / rho_s),   gamma_p_dot = sqrt(2 D^p : D^p) = d_lambda / dt,
///   mu(I) = mu_s + (mu_2 - mu_s) I / (I_0 + I),
/// with mu = sqrt(J2) / p = 3 alpha the cone's own friction (sqrt(J2) = tau, the shear stress of
/// a simple shear with equal normal stresses): mu_s = 3 alpha_phi(eps_p) is the static cone of
/// the match (softening acts on it), mu_2 = 3 alpha of phi'_2 under the same match. The return
/// solves f(sigma, mu(I(d_lambda))) = 0 for d_lambda (backward Euler in the rate too), so a
/// steady shear at rate gamma_dot holds sqrt(J2) = mu(I(gamma_dot)) p + k_c exactly. Only states
/// in compression (p > 0 after the return) take the rate part; the apex and the tension cut-off
/// are those of the static cone.
struct InertialFriction {
  double tan_phi2 = 0;  ///< tan(phi'_2), the limiting friction angle at large I [-]
  double i0 = 0.279;    ///< I_0 [-]
  double d = 0;         ///< grain diameter d [m]; 0: rate-independent
  double rho_s = 2650;  ///< grain density rho_s [kg/m3]
  bool active() const { return d > 0; }
};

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
  DruckerPrager(const Elasticity& elasticity, const Strength& strength, DruckerPragerMatch match,
                const InertialFriction& rheology = {});

  /// Advances the state by the total strain increment d_eps and the spin increment d_spin
  /// (W dt, see rotate_by_spin): Jaumann rotation of the stress, elastic predictor, return
  /// mapping. With tangent != nullptr also writes the consistent (algorithmic) tangent.
  Regime update(PlasticState& state, const Tensor2& d_eps, const Tensor2& d_spin,
                Tangent* tangent = nullptr) const;
  /// The same over a time increment dt [s]: with the mu(I) rheology the friction of the
  /// return follows the rate of the plastic flow d_lambda / dt (dt <= 0: the static cone).
  Regime update(PlasticState& state, const Tensor2& d_eps, const Tensor2& d_spin, double dt) const;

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
  /// The return of the mu(I) rheology over dt (the static frozen_return where it does not
  /// apply: no rheology, dt <= 0, an elastic, apex or tension state, or p <= 0 on the cone).
  Regime frozen_return(const Tensor2& trial, double eps_p, double dt, Tensor2& stress) const;
  const InertialFriction& rheology() const { return rheology_; }
  /// mu_2 = 3 alpha(phi'_2), the cone's friction at large I (the static one without rheology).
  double mu_limit() const { return 3.0 * alpha_2_; }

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

  /// The cone at eps_p and the invariants of a trial stress, as both returns start.
  struct ConeTrial {
    double a, k, b;  ///< alpha_phi, k_c, alpha_psi capped at alpha_phi
    double K, G;     ///< bulk and shear moduli [Pa]
    double I1, sj;   ///< tr(trial) and sqrt(J2(trial)) [Pa]
    Tensor2 s;       ///< dev(trial) [Pa]
  };
  ConeTrial cone_trial(const Tensor2& trial, double eps_p) const;

  DruckerPragerMatch match_;
  double alpha_psi_;
  double tan_phi0_, tan_phir_;  ///< tan(phi'_0), tan(phi'_r) [-]
  InertialFriction rheology_;
  double alpha_2_ = 0;  ///< alpha of phi'_2 under the match
};

}  // namespace geohazard::materials
