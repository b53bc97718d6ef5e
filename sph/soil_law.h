#pragma once
/// The constitutive law of the SPH soil module behind one call per particle: linear elastic
/// (Hooke with the Jaumann rotation), Drucker-Prager (softening, tension cut-off, non-associated
/// flow, plane-strain / outer / inner Mohr-Coulomb match) or Mohr-Coulomb (the FEM stage's law:
/// softening, non-associated flow, corner and apex returns), both from materials/.

#include <optional>

#include "materials/drucker_prager.h"
#include "materials/elastic.h"
#include "materials/mohr_coulomb.h"

namespace geohazard::sph {

class SoilLaw {
 public:
  enum class Model { elastic, drucker_prager, mohr_coulomb };
  SoilLaw(Model model, const materials::Elasticity& elasticity, const materials::Strength& strength,
          materials::DruckerPragerMatch match, const materials::InertialFriction& rheology = {});

  /// Advances the state by the strain increment d_eps [-] and the spin increment d_spin = W dt
  /// [-] over the time step dt [s] (tension positive, full 3D tensors; plane strain passes zero
  /// eps_zz). Returns the regime of the update (always elastic for the elastic law).
  materials::Regime advance(materials::PlasticState& state, const materials::Tensor2& d_eps,
                            const materials::Tensor2& d_spin, double dt) const {
    if (dp_) return dp_->update(state, d_eps, d_spin, dt);
    if (mc_) return mc_->update(state, d_eps, d_spin);
    state.stress = materials::rotate_by_spin(state.stress, d_spin) +
                   elasticity_.stress_increment(d_eps);
    return materials::Regime::elastic;
  }

  /// The yield function f(sigma, eps_p) [Pa] (<= 0 admissible; -1 for the elastic law) and the
  /// stress scale it is compared against.
  double yield_function(const materials::Tensor2& sigma, double eps_p) const;
  double yield_scale(const materials::Tensor2& sigma) const;

  Model model() const { return model_; }
  static const char* name(Model model);
  const materials::Elasticity& elasticity() const { return elasticity_; }
  /// The strength of a plastic law (peak, residual, softening, dilation).
  const materials::Strength& strength() const { return dp_ ? dp_->strength() : mc_->strength(); }
  /// The Drucker-Prager law; only for Model::drucker_prager.
  const materials::DruckerPrager& drucker_prager() const { return *dp_; }

 private:
  Model model_;
  materials::Elasticity elasticity_;
  std::optional<materials::DruckerPrager> dp_;
  std::optional<materials::MohrCoulomb> mc_;
};

}  // namespace geohazard::sph
