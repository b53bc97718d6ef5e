#pragma once
/// Weakly compressible water (WCSPH): Tait equation of state, Monaghan artificial viscosity,
/// optional laminar viscosity, delta-SPH density diffusion, and fixed dummy-particle walls whose
/// pressure is extrapolated from the fluid (Adami, Hu & Adams 2012), with free or no slip.
///
/// Momentum:   dv_i/dt = -sum_j m_j [(p_i + p_j)/(rho_i rho_j) + Pi_ij] grad_i W_ij + b
/// Continuity: drho_i/dt = rho_i sum_j (m_j/rho_j) v_ij . grad_i W_ij + D_i
/// Tait:       p = B [(rho/rho_0)^gamma - 1] + p_0,  B = c_0^2 rho_0 / gamma
/// Viscosity:  Pi_ij = (-alpha_pi c_0 mu_ij + beta_pi mu_ij^2) / rho_ij for v_ij . x_ij < 0,
///             mu_ij = h v_ij . x_ij / (r_ij^2 + 0.01 h^2)          (Monaghan 1992)
/// Diffusion:  D_i = delta h c_0 sum_j psi_ij . grad_i W_ij V_j, psi_ij = 2 (rho_ji - rho^H_ji) x_ji/r^2
///             with the hydrostatic part rho^H_ji removed (Fourtakas et al. 2019) or not (Molteni &
///             Colagrossi 2009).

#include "sph/module.h"

namespace geohazard::sph {

class WaterModule : public Module {
 public:
  static void declare_parameters(core::ParameterSchema& schema);
  WaterModule(const core::Parameters& prm, const Environment& env);

  const char* name() const override { return "water"; }
  std::vector<Field> fields() const override;
  void initialize(ParticleSet& particles) override;
  void configuration_rates(ParticleSet& particles, const NeighbourList& neighbours) override;
  void update_configuration(ParticleSet& particles, double dt) override;
  void prepare(ParticleSet& particles, const NeighbourList& neighbours) override;
  void interact(ParticleSet& particles, const NeighbourList& neighbours) override;
  double stable_time_step(const ParticleSet& particles) const override;
  nlohmann::json report() const override;
  double speed_limit() const override { return c0_; }

  double rest_density() const { return rho0_; }
  double sound_speed() const { return c0_; }
  double alpha_pi() const { return alpha_pi_; }
  double beta_pi() const { return beta_pi_; }
  /// Laminar kinematic viscosity nu [m2/s].
  double viscosity() const { return nu_; }
  /// Tait pressure [Pa] of density rho [kg/m3], cut off at the cavitation pressure.
  double pressure(double rho) const;
  /// Density [kg/m3] of pressure p [Pa] (inverse Tait).
  double density(double p) const;

 private:
  template <class K>
  void extrapolate_walls(ParticleSet& particles, const NeighbourList& neighbours, const K& kernel);
  template <class K>
  void continuity_with(ParticleSet& particles, const NeighbourList& neighbours, const K& kernel);
  template <class K>
  void momentum_with(ParticleSet& particles, const NeighbourList& neighbours, const K& kernel);

  enum class Diffusion { none, molteni, fourtakas };
  Environment env_;
  double rho0_;          ///< rest density rho_0 [kg/m3]
  double c0_;            ///< numerical sound speed c_0 [m/s]
  double gamma_;         ///< Tait exponent [-]
  double B_;             ///< Tait stiffness [Pa]
  double p0_;            ///< background pressure [Pa]
  double p_cavitation_;  ///< sph.water.cavitation_pressure: the Tait pressure's floor [Pa]
  double alpha_pi_;      ///< artificial viscosity alpha_pi [-]
  double beta_pi_;       ///< artificial viscosity beta_pi [-]
  double nu_;            ///< laminar kinematic viscosity [m2/s]
  double delta_;         ///< density diffusion coefficient delta [-]
  Diffusion diffusion_;
  bool no_slip_;
  double mu_max_ = 0;    ///< max |mu_ij| of the last interaction [m/s]
};

}  // namespace geohazard::sph
