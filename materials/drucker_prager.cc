#include "materials/drucker_prager.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "materials/return_mapping.h"

namespace geohazard::materials {

void DruckerPrager::coefficients(DruckerPragerMatch match, double tan_phi, double c,
                                 double& alpha, double& k)
{
  switch (match) {
    case DruckerPragerMatch::plane_strain: {
      const double d = std::sqrt(9.0 + 12.0 * tan_phi * tan_phi);
      alpha = tan_phi / d;
      k = 3.0 * c / d;
      return;
    }
    case DruckerPragerMatch::outer:
    case DruckerPragerMatch::inner: {
      // sin and cos of phi = atan(tan_phi), 0 <= phi < 90 deg.
      const double co = 1.0 / std::sqrt(1.0 + tan_phi * tan_phi), s = tan_phi * co;
      const double d = std::sqrt(3.0) * (match == DruckerPragerMatch::outer ? 3.0 - s : 3.0 + s);
      alpha = 2.0 * s / d;
      k = 6.0 * c * co / d;
      return;
    }
  }
}

DruckerPrager::DruckerPrager(const Elasticity& elasticity, const Strength& strength,
                             DruckerPragerMatch match)
    : el_(elasticity),
      st_(strength),
      match_(match),
      tan_phi0_(std::tan(strength.phi0)),
      tan_phir_(std::tan(strength.phir))
{
  double k_unused;
  coefficients(match_, std::tan(st_.psi), 0.0, alpha_psi_, k_unused);
}

double DruckerPrager::alpha_phi(double eps_p) const
{
  double a, k;
  coefficients(match_, tan_phi(eps_p), st_.cohesion(eps_p), a, k);
  return a;
}

double DruckerPrager::k_c(double eps_p) const
{
  double a, k;
  coefficients(match_, tan_phi(eps_p), st_.cohesion(eps_p), a, k);
  return k;
}

double DruckerPrager::tension_limit(double eps_p) const
{
  double a, k;
  coefficients(match_, tan_phi(eps_p), st_.cohesion(eps_p), a, k);
  const double apex = a > 0.0 ? k / (3.0 * a) : std::numeric_limits<double>::infinity();
  return st_.tension_cutoff >= 0.0 ? std::min(st_.tension_cutoff, apex) : apex;
}

double DruckerPrager::yield_function(const Tensor2& sigma, double eps_p) const
{
  double a, k;
  coefficients(match_, tan_phi(eps_p), st_.cohesion(eps_p), a, k);
  return a * trace(sigma) + std::sqrt(j2(sigma)) - k;
}

Regime DruckerPrager::frozen_return(const Tensor2& trial, double eps_p, Tensor2& stress) const
{
  double a, k;
  coefficients(match_, tan_phi(eps_p), st_.cohesion(eps_p), a, k);
  // The dilatancy cannot exceed the current friction (softened phi below psi).
  const double b = std::min(alpha_psi_, a);
  const double K = el_.bulk_modulus(), G = el_.shear_modulus();
  const double I1 = trace(trial);
  const Tensor2 s = deviator(trial);
  const double sj = std::sqrt(0.5 * (s.array() * s.array()).sum());
  const double apex = a > 0.0 ? k / a : std::numeric_limits<double>::infinity();
  const double cap = st_.tension_cutoff >= 0.0 ? std::min(3.0 * st_.tension_cutoff, apex) : apex;
  const double f = a * I1 + sj - k;
  const double scale = std::abs(a * I1) + sj + std::abs(k);
  const Tensor2 I = Tensor2::Identity();

  if (f <= 1e-14 * scale && I1 <= cap) {
    stress = trial;
    return Regime::elastic;
  }
  if (f > 0.0) {
    const double d_lambda = f / (G + 9.0 * K * a * b);
    const double sj_new = sj - G * d_lambda;
    const double I1_new = I1 - 9.0 * K * b * d_lambda;
    if (sj_new >= 0.0 && I1_new <= cap) {
      stress = (sj > 0.0 ? sj_new / sj : 0.0) * s + (I1_new / 3.0) * I;
      return Regime::surface;
    }
    if (sj_new < 0.0 && cap >= apex) {
      stress = (apex / 3.0) * I;
      return Regime::apex;
    }
  }
  // Tension cut-off I1 = cap: keep the deviator if it is admissible there (closest point on the
  // plane), otherwise the circle where the plane meets the cone.
  const double sj_max = std::max(k - a * cap, 0.0);
  stress = (sj > sj_max && sj > 0.0 ? sj_max / sj : 1.0) * s + (cap / 3.0) * I;
  return Regime::tension;
}

Regime DruckerPrager::update(PlasticState& state, const Tensor2& d_eps, const Tensor2& d_spin,
                             Tangent* tangent) const
{
  return integrate(*this, state, d_eps, d_spin, tangent);
}

} // namespace geohazard::materials
