#pragma once
/// Frictional-cohesive strength with strain softening: c'(eps_p) and phi'(eps_p) from their
/// peak values (c'_0, phi'_0) to residual values (c'_r, phi'_r) against the accumulated
/// deviatoric plastic strain eps_p (the thesis' \bar{epsilon}_p). Shared by Drucker-Prager and
/// Mohr-Coulomb.
///
///   linear:       x(eps_p) = x_0 + (x_r - x_0) min(eps_p / eps_r, 1)
///   exponential:  x(eps_p) = x_r + (x_0 - x_r) exp(-eps_p / eps_r)
/// for x = c' and x = tan(phi'), as strength reduction and most softening SPH/MPM models use.

namespace geohazard::materials {

enum class SofteningLaw { none, linear, exponential };

struct Strength {
  double c0 = 0;        ///< peak cohesion intercept c'_0 [Pa]
  double phi0 = 0;      ///< peak friction angle phi'_0 [rad]
  double cr = 0;        ///< residual cohesion intercept c'_r [Pa] (softening only)
  double phir = 0;      ///< residual friction angle phi'_r [rad] (softening only)
  double psi = 0;       ///< dilation angle psi [rad], 0 <= psi <= phi'_0 (psi = phi: associated)
  double tension_cutoff = -1;  ///< tensile strength sigma_t [Pa]; < 0: the cone's own apex
  SofteningLaw softening = SofteningLaw::none;
  double eps_r = 1;     ///< softening strain eps_p,r [-]: end (linear) or e-folding (exponential)

  /// c'(eps_p) [Pa].
  double cohesion(double eps_p) const;
  /// tan(phi'(eps_p)) [-].
  double tan_friction(double eps_p) const;
  /// The weight w of the residual values at eps_p, x = x_0 + (x_r - x_0) w: 0 at peak, 1 at
  /// residual [-]. A law that caches tan(phi'_0) and tan(phi'_r) forms tan(phi') with it.
  double residual_fraction(double eps_p) const;
  /// d c' / d eps_p [Pa] and d tan(phi') / d eps_p [-] (for the return mapping).
  double cohesion_slope(double eps_p) const;
  double tan_friction_slope(double eps_p) const;
  /// The same strength with c' and tan(phi') divided by a factor F (strength reduction method).
  Strength reduced(double factor) const;
};

}  // namespace geohazard::materials
