#pragma once
/// Water on soil: the water sees the soil particles as a moving boundary, the soil carries the
/// water pressure as a traction on its surface (Adami, Hu & Adams 2012 for the boundary; the
/// soil is impermeable, its stress total).
///
/// Each soil particle j near the water takes the water pressure extrapolated from its water
/// neighbours with the soil's own acceleration (Adami et al. 2012, eq. 27),
///   p_j = sum_i [p_i + rho_i (g - a_j) . x_ji] W_ij / sum_i W_ij,
/// the water density rho_j of p_j (inverse Tait) and the water mass of its volume,
/// m_j = rho_0 V_j with V_j = m_j^soil / rho_j^soil. The pair term is the water module's
///   a_i += -m_j [(p_i + p_j)/(rho_i rho_j) + Pi_ij] grad_i W_ij + laminar viscosity,
/// with the soil velocity in the artificial and laminar viscosity, and continuity
///   drho_i/dt += rho_i V_j (v_i - v_j) . grad_i W_ij.
/// The soil particle gets the opposite force, a_j -= (m_i / m_j^soil) times the water's pair
/// acceleration, so the pair conserves momentum exactly: with the soil's stress term of the same
/// (p_i + p_j) form, a soil surface under a hydrostatic load is in equilibrium.

#include <vector>

#include "sph/interaction.h"

namespace geohazard::sph {

class WaterModule;
class SoilModule;

class WaterSoilInteraction : public Interaction {
 public:
  WaterSoilInteraction(const WaterModule& water, SoilModule& soil, const Environment& env);

  const char* name() const override { return "water:soil"; }
  void initialize(ParticleSet& water, ParticleSet& soil) override;
  void configuration_rates(ParticleSet& water, ParticleSet& soil, const CrossLists& lists) override;
  void prepare(const ParticleSet& water, const ParticleSet& soil, const CrossLists& lists) override;
  void interact(ParticleSet& water, ParticleSet& soil, const CrossLists& lists) override;
  double stable_time_step() const override;
  nlohmann::json report() const override;

 private:
  /// The water pressure p_j at each soil particle j with water neighbours, continued from them
  /// hydrostatically (into p, 0 elsewhere), and 1 in has where it has them.
  template <class K>
  void extrapolate(const ParticleSet& water, const ParticleSet& soil, const NeighbourList& ba,
                   const K& kernel, std::vector<double>& p, std::vector<unsigned char>* has) const;
  template <class K>
  void forces(ParticleSet& water, ParticleSet& soil, const CrossLists& lists, const K& kernel);

  const WaterModule& water_;
  /// The soil module takes the water pressure at its surface for its pore flow
  /// (SoilModule::free_water_pressure).
  SoilModule& soil_;
  Environment env_;
  std::vector<double> p_, rho_;  ///< water pressure [Pa] and density [kg/m3] at each soil particle
  std::vector<unsigned char> has_;  ///< 1 where the soil particle has water neighbours
  double mu_max_ = 0;            ///< max |mu_ij| of the last interaction [m/s]
};

}  // namespace geohazard::sph
