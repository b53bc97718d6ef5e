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
                             DruckerPragerMatch match, const InertialFriction& rheology)
    : el_(elasticity),
      st_(strength),
      match_(match),
      tan_phi0_(std::tan(strength.phi0)),
      tan_phir_(std::tan(strength.phir)),
      rheology_(rheology) {
  double k_unused;
  coefficients(match_, std::tan(st_.psi), 0.0, alpha_psi_, k_unused);
  coefficients(match_, rheology_.active() ? rheology_.tan_phi2 : tan_phi0_, 0.0, alpha_2_,
               k_unused);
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

DruckerPrager::ConeTrial DruckerPrager::cone_trial(const Tensor2& trial, double eps_p) const {
  ConeTrial c;
  coefficients(match_, tan_phi(eps_p), st_.cohesion(eps_p), c.a, c.k);
  // The dilatancy cannot exceed the current friction (softened phi below psi).
  c.b = std::min(alpha_psi_, c.a);
  c.K = el_.bulk_modulus();
  c.G = el_.shear_modulus();
  c.I1 = trace(trial);
  c.s = deviator(trial);
  c.sj = std::sqrt(0.5 * (c.s.array() * c.s.array()).sum());
  return c;
}

Regime DruckerPrager::frozen_return(const Tensor2& trial, double eps_p, Tensor2& stress) const {
  const ConeTrial c = cone_trial(trial, eps_p);
  const double a = c.a, k = c.k, b = c.b, K = c.K, G = c.G, I1 = c.I1, sj = c.sj;
  const Tensor2& s = c.s;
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

Regime DruckerPrager::frozen_return(const Tensor2& trial, double eps_p, double dt,
                                    Tensor2& stress) const {
  const Regime regime = frozen_return(trial, eps_p, stress);
  if (regime != Regime::surface || !rheology_.active() || !(dt > 0.0)) return regime;
  const ConeTrial c = cone_trial(trial, eps_p);
  const double a_s = c.a, k = c.k, b = c.b, K = c.K, G = c.G, I1 = c.I1, sj = c.sj;
  const Tensor2& s = c.s;
  // The static return's d_lambda bounds the root: there F <= 0, since mu(I) >= mu_s and the
  // pressure stays positive on [0, x_s] (the trial is in compression and b >= 0).
  const double x_s = (a_s * I1 + sj - k) / (G + 9.0 * K * a_s * b);
  if (!(x_s > 0.0) || I1 >= 0.0) return regime;
  const double da = std::max(alpha_2_ - a_s, 0.0);
  const double rate_scale = rheology_.d * std::sqrt(rheology_.rho_s) / dt;
  // F(x) = sqrt(J2)(x) + alpha(I(x)) I1(x) - k, strictly decreasing in x where I1(x) < 0.
  auto F = [&](double x, double& dF) {
    const double I1x = I1 - 9.0 * K * b * x;
    const double p = -I1x / 3.0;
    const double I = x * rate_scale / std::sqrt(p);
    const double w = I / (rheology_.i0 + I);
    const double dw_dI = rheology_.i0 / ((rheology_.i0 + I) * (rheology_.i0 + I));
    const double dI_dx = rate_scale / std::sqrt(p) - I * 1.5 * K * b / p;
    const double a = a_s + da * w;
    dF = -G - 9.0 * K * b * a + da * dw_dI * dI_dx * I1x;
    return sj - G * x + a * I1x - k;
  };
  // Safeguarded Newton on the bracket [0, x_s], F(0) > 0 >= F(x_s).
  double lo = 0.0, hi = x_s, x = x_s, dF = 0.0;
  double r = F(x, dF);
  const double tol = 1e-13 * (sj + std::abs(a_s * I1) + std::abs(k));
  for (int it = 0; it < 100 && std::abs(r) > tol; ++it) {
    (r > 0.0 ? lo : hi) = x;
    double next = dF < 0.0 ? x - r / dF : 0.5 * (lo + hi);
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (hi - lo <= 1e-15 * x_s) break;
    x = next;
    r = F(x, dF);
  }
  const double sj_new = sj - G * x;
  stress =
      (sj > 0.0 ? sj_new / sj : 0.0) * s + ((I1 - 9.0 * K * b * x) / 3.0) * Tensor2::Identity();
  return Regime::surface;
}

namespace {
/// The law with its return taken over a time increment (for the shared integration).
struct RateReturn {
  const DruckerPrager& law;
  double dt;
  const Elasticity& elasticity() const { return law.elasticity(); }
  const Strength& strength() const { return law.strength(); }
  Regime frozen_return(const Tensor2& trial, double eps_p, Tensor2& stress) const {
    return law.frozen_return(trial, eps_p, dt, stress);
  }
};
}  // namespace

Regime DruckerPrager::update(PlasticState& state, const Tensor2& d_eps, const Tensor2& d_spin,
                             Tangent* tangent) const
{
  return integrate(*this, state, d_eps, d_spin, tangent);
}

Regime DruckerPrager::update(PlasticState& state, const Tensor2& d_eps, const Tensor2& d_spin,
                             double dt) const {
  if (!rheology_.active()) return integrate(*this, state, d_eps, d_spin, nullptr);
  return integrate(RateReturn{*this, dt}, state, d_eps, d_spin, nullptr);
}

} // namespace geohazard::materials
