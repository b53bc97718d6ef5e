#pragma once
/// The constitutive law of the SPH soil module behind one call per particle: linear elastic
/// (Hooke with the Jaumann rotation) or Drucker-Prager from materials/ (softening, tension
/// cut-off, non-associated flow, plane-strain / outer / inner Mohr-Coulomb match).

#include <optional>


#include "materials/drucker_prager.h"
#include "materials/elastic.h"

namespace geohazard::sph {

class SoilLaw {
 public:
  enum class Model { elastic, drucker_prager };
  SoilLaw(Model model, const materials::Elasticity& elasticity, const materials::Strength& strength,
          materials::DruckerPragerMatch match);

  /// Advances the state by the strain increment d_eps [-] and the spin increment d_spin = W dt
  /// [-] (tension positive, full 3D tensors; plane strain passes zero eps_zz). Returns the
  /// regime of the update (always elastic for the elastic law).
  materials::Regime advance(materials::PlasticState& state, const materials::Tensor2& d_eps,
                            const materials::Tensor2& d_spin) const {
#ifndef GEOHAZARD_SOIL_NO_DP
    if (dp_) return dp_->update(state, d_eps, d_spin);
#endif
    state.stress = materials::rotate_by_spin(state.stress, d_spin) +
                   elasticity_.stress_increment(d_eps);
    return materials::Regime::elastic;
  }

  Model model() const { return model_; }
  const materials::Elasticity& elasticity() const { return elasticity_; }
  /// The Drucker-Prager law; only for Model::drucker_prager.
  const materials::DruckerPrager& drucker_prager() const { return *dp_; }

 private:
  Model model_;
  materials::Elasticity elasticity_;
  std::optional<materials::DruckerPrager> dp_;
};

}  // namespace geohazard::sph
