#include "materials/strength.h"

#include <algorithm>
#include <cmath>

namespace geohazard::materials {

namespace {
/// Weight of the residual value at eps_p: 0 at peak, 1 at residual.
double residual_weight(SofteningLaw law, double eps_p, double eps_r)
{
  switch (law) {
    case SofteningLaw::none:
      return 0.0;
    case SofteningLaw::linear:
      return eps_p >= eps_r ? 1.0 : eps_p / eps_r;
    case SofteningLaw::exponential:
      return 1.0 - std::exp(-eps_p / eps_r);
  }
  return 0.0;
}

double residual_weight_slope(SofteningLaw law, double eps_p, double eps_r)
{
  switch (law) {
    case SofteningLaw::none:
      return 0.0;
    case SofteningLaw::linear:
      return eps_p >= eps_r ? 0.0 : 1.0 / eps_r;
    case SofteningLaw::exponential:
      return std::exp(-eps_p / eps_r) / eps_r;
  }
  return 0.0;
}
} // namespace

double Strength::cohesion(double eps_p) const
{
  return c0 + (cr - c0) * residual_weight(softening, eps_p, eps_r);
}

double Strength::tan_friction(double eps_p) const
{
  const double t0 = std::tan(phi0), tr = std::tan(phir);
  return t0 + (tr - t0) * residual_weight(softening, eps_p, eps_r);
}

double Strength::residual_fraction(double eps_p) const
{
  return residual_weight(softening, eps_p, eps_r);
}

double Strength::cohesion_slope(double eps_p) const
{
  return (cr - c0) * residual_weight_slope(softening, eps_p, eps_r);
}

double Strength::tan_friction_slope(double eps_p) const
{
  return (std::tan(phir) - std::tan(phi0)) * residual_weight_slope(softening, eps_p, eps_r);
}

Strength Strength::reduced(double factor) const
{
  Strength s = *this;
  s.c0 = c0 / factor;
  s.cr = cr / factor;
  s.phi0 = std::atan(std::tan(phi0) / factor);
  s.phir = std::atan(std::tan(phir) / factor);
  // The dilation angle cannot exceed the reduced friction angle.
  s.psi = std::min(psi, s.phi0);
  return s;
}

} // namespace geohazard::materials
