// The constitutive law of the SPH soil module behind one call per particle (sph/soil_law.h).
#include "sph/soil_law.h"

#include <cmath>

namespace geohazard::sph {

SoilLaw::SoilLaw(Model model, const materials::Elasticity& elasticity,
                 const materials::Strength& strength, materials::DruckerPragerMatch match,
                 const materials::InertialFriction& rheology)
    : model_(model), elasticity_(elasticity) {
  if (model == Model::drucker_prager) dp_.emplace(elasticity, strength, match, rheology);
  if (model == Model::mohr_coulomb) mc_.emplace(elasticity, strength);
}

double SoilLaw::yield_function(const materials::Tensor2& sigma, double eps_p) const {
  if (dp_) return dp_->yield_function(sigma, eps_p);
  if (mc_) return mc_->yield_function(sigma, eps_p);
  return -1;
}

double SoilLaw::yield_scale(const materials::Tensor2& sigma) const {
  const double c = dp_ ? dp_->k_c(0) : mc_ ? mc_->strength().c0 : 0.0;
  return std::abs(materials::trace(sigma)) + std::sqrt(materials::j2(sigma)) + c;
}

const char* SoilLaw::name(Model model) {
  switch (model) {
    case Model::elastic:
      return "elastic";
    case Model::mohr_coulomb:
      return "mohr_coulomb";
    default:
      return "drucker_prager";
  }
}

}  // namespace geohazard::sph
