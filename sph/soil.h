#pragma once
/// Elasto-plastic soil in SPH (Bui, Fukagawa, Sako & Ohno 2008): total-stress form of the
/// momentum equation, stress updated per particle through materials/ with the velocity
/// gradient of v(n+1/2), fixed dummy-particle walls with free slip, no slip or Coulomb friction.
/// A free-slip (or friction) wall is a plane of symmetry for the velocity: each wall particle
/// lends the soil velocity at its mirror image with the normal components reversed.
///
/// Momentum:   dv_i/dt = sum_j m_j (sigma_i/rho_i^2 + sigma_j/rho_j^2 - Pi_ij I
///                                   + f_ij^eta (R_i + R_j)) . grad_i W_ij + b   (tension positive)
/// Gradient:   (grad v)_i = -sum_j V_j v_ij (x) L_i grad_i W_ij,   V_j = m_j / rho_j
/// Continuity: drho_i/dt = -rho_i tr(grad v)_i
/// Stress:     d_eps = sym(grad v) dt, d_W = skew(grad v) dt -> materials/ (Jaumann rotation
///             by Hughes-Winget, then the elastic predictor and the return mapping)
/// Viscosity:  Pi_ij = (-alpha_pi c_p mu_ij + beta_pi mu_ij^2) / rho_ij (Monaghan 1992)
/// Art. stress: R_i = -epsilon sigma'_i / rho_i^2 on the tensile principal stresses, rotated back;
///             f_ij = W_ij / W(dp)  (Gray, Monaghan & Swift 2001; Bui et al. 2008: eta = 2.55)
/// Correction: L_i = (sum_j V_j grad_i W_ij (x) x_ji)^-1 (Bonet & Lok 1999), symmetrised
///             (L_i + L_j)/2 in the momentum equation so that pair forces stay antisymmetric.
/// Damping:    a_i -= xi_l |a_i + b| sign(v_i) (local, Cundall) + C_d v_i (viscous).
///
/// Soil particles are the moving (Kind::fluid) particles of the scene.

#include <string>
#include <utility>
#include <vector>

#include "materials/retention.h"
#include "sph/anisotropic_darcy.h"
#include "sph/module.h"
#include "sph/soil_law.h"
#include "sph/wall_boxes.h"

namespace geohazard::sph {

/// One soil material of a body: its law and the properties read beside it.
struct SoilMaterial {
  std::string name;     ///< as listed in sph.soil.materials ("soil" for the single material)
  std::string section;  ///< scene section of its keys (sph.soil or sph.soil.NAME)
  double rho0;          ///< initial density rho_0 [kg/m3]
  SoilLaw law;
  double k0;         ///< K0 of the initial stress [-]
  double tan_delta;  ///< tan of the basal friction angle delta against the walls [-]
  double c_p;        ///< P-wave speed sqrt((K + 4G/3) / rho_0) [m/s]
  /// Hydraulic conductivity k_h of pore_pressure = consolidating (Darcy: q = -K grad h), across
  /// gravity [m/s].
  double k_h = 0;
  /// sph.soil.retention not none: the pores hold water and air below the air entry, with the
  /// saturation S(psi) and relative conductivity k_rel(psi) of the retention law at the
  /// pressure head psi = u / gamma_w (pore_pressure = consolidating).
  bool unsaturated = false;
  materials::Retention retention;
  double porosity = 0.4;  ///< n_0 [-] (the water content n S of an unsaturated material)
  /// sph.soil.kozeny_carman: k follows the porosity of the particle's current volume.
  bool kozeny_carman = false;
  /// k_v / k_h: the conductivity along gravity is k_v = a k_h (sph/anisotropic_darcy.h) [-].
  double anisotropy = 1;
};

class SoilModule : public Module {
 public:
  enum class Wall { free_slip, no_slip, friction };
  enum class InitialStress { k0, zero, file };
  enum class PorePressure { none, carried, dissipating, undrained, consolidating };

  /// Names and densities [kg/m3] of the materials of sph.soil, in material-index order (the
  /// particle sources are filled with them before the module is built).
  /// The keys of the pore pressure rule that can be checked without the particle file (a
  /// coupled scene builds the module only after the coupling stage); throws InputError.
  static void check_pore_pressure_keys(const core::Parameters& prm);
  static std::vector<std::pair<std::string, double>> material_densities(const core::Parameters& prm);

  static void declare_parameters(core::ParameterSchema& schema);
  /// Reads and checks sph.soil.*; throws InputError naming the key.
  SoilModule(const core::Parameters& prm, const Environment& env);

  const char* name() const override { return "soil"; }
  std::vector<Field> fields() const override;
  void initialize(ParticleSet& particles) override;
  /// The drained walls' heads at time t [s] (a head given as a time series).
  void set_time(double t) override;
  void configuration_rates(ParticleSet& particles, const NeighbourList& neighbours) override;
  void update_configuration(ParticleSet& particles, double dt) override;
  void prepare(ParticleSet& particles, const NeighbourList& neighbours) override;
  void interact(ParticleSet& particles, const NeighbourList& neighbours) override;
  double stable_time_step(const ParticleSet& particles) const override;
  /// The largest yield function f / (|tr sigma| + sqrt(J2) + c) of the initial stress over the
  /// soil particles (> 0: a particle starts outside its yield surface); -1e300 before
  /// initialize and for the elastic law.
  double initial_yield_excess() const { return initial_yield_excess_; }
  nlohmann::json report() const override;
  double speed_limit() const override { return c_p_; }
  std::size_t bytes() const override;
  /// Throws InputError naming sph.soil.drained_walls for a box that holds the surface point of
  /// no wall particle (a drained boundary on no particle).
  void check_particles(const ParticleSet& particles) const override;

  int n_materials() const override { return static_cast<int>(materials_.size()); }
  InitialStress initial_stress() const { return initial_stress_; }
  const std::vector<SoilMaterial>& materials() const { return materials_; }
  /// Properties of material 0 (the single material of a scene without sph.soil.materials).
  double density() const { return materials_.front().rho0; }
  /// Largest P-wave speed c_p = sqrt((K + 4G/3) / rho_0) of the materials [m/s].
  double wave_speed() const { return c_p_; }
  double k0() const { return materials_.front().k0; }
  const SoilLaw& law() const { return materials_.front().law; }
  /// Largest number of plastic (non-elastic) updates in one step since the start.
  long plastic_updates() const { return plastic_updates_; }
  /// Bishop's chi of a particle of material m at pore pressure u: S(u / gamma_w) where an
  /// unsaturated material holds a suction (u < 0), 1 otherwise; the effective stress is
  /// sigma' = sigma + chi u I (tension positive, u compression positive).
  double bishop_chi(const SoilMaterial& m, double u) const;
  /// Water content theta(u) = n S(u / gamma_w) + u / K_f of an unsaturated material per unit
  /// volume of the mixture [-] (soil_unsaturated.cc).
  double water_content(const SoilMaterial& m, double u) const;
  /// Its capacity d theta / du [1/Pa] (> 0: at least 1 / K_f).
  double water_capacity(const SoilMaterial& m, double u) const;
  /// The u at which water_content(m, u) = theta [Pa], by Newton's method from guess inside a
  /// bracket kept by bisection (theta is strictly increasing in u).
  double pore_pressure_at(const SoilMaterial& m, double theta, double guess) const;
  /// Free water over a consolidating soil with a drained surface: the pore flow takes, at each
  /// drained surface particle with water neighbours, the water body's pressure at the surface
  /// as its u_s (in place of sph.soil.surface_pore_pressure), so that a pond or a reservoir
  /// drains the soil under it at its own, varying, pressure.
  bool takes_free_water() const { return pore_ == PorePressure::consolidating && drained_surface_; }
  /// Per soil particle (index order of the step) the water pressure continued hydrostatically
  /// from its water neighbours to its position, p(x_i) [Pa], and 1 where it has water
  /// neighbours; the water:soil interaction fills them in its configuration_rates, before the
  /// soil's update_configuration.
  std::vector<double>& free_water_pressure() { return free_water_p_; }
  std::vector<unsigned char>& under_free_water() { return free_water_on_; }

 private:
  template <class K>
  void geometry_pass(ParticleSet& particles, const NeighbourList& neighbours, const K& kernel);
  /// Field::wall_velocity of the wall particles of free-slip and friction walls: the soil
  /// velocity at the wall image with its normal components reversed.
  template <class K>
  void wall_image_velocities(ParticleSet& particles, const NeighbourList& neighbours,
                             const K& kernel);
  template <class K>
  void velocity_gradient_with(ParticleSet& particles, const NeighbourList& neighbours,
                              const K& kernel);
  template <class K>
  void extrapolate_walls(ParticleSet& particles, const NeighbourList& neighbours, const K& kernel);
  template <class K>
  void momentum_with(ParticleSet& particles, const NeighbourList& neighbours, const K& kernel);
  void compute_artificial_stress(ParticleSet& particles);
  /// pore_pressure = consolidating: Darcy flow of the pore water over the step dt, in as many
  /// explicit sub-steps as the flow's own stability needs (positions fixed within the step);
  /// u and the total stress change together, the effective stress stays (soil_pore_flow.cc).
  void advance_pore_flow(ParticleSet& particles, double dt);
  /// advance_pore_flow with unsaturated materials: sub-steps of the water content, each as long
  /// as the capacities at the current u allow (soil_pore_flow.cc).
  void advance_unsaturated_flow(ParticleSet& particles, double dt);
  /// The flow's coefficients at the step's positions (flow_coef_, flow_diag_, flow_const_);
  /// returns the largest diagonal rate a_ii [1/s] (a sub-step must keep dt a_ii <= 1).
  template <class K>
  double prepare_pore_flow(const ParticleSet& particles, const NeighbourList& neighbours,
                           const K& kernel);
  /// phi of each wall particle's image (wall_phi_); classify: also whether the image lies in
  /// the soil (wall_inside_).
  template <class K>
  void wall_image_phi(const ParticleSet& particles, const NeighbourList& neighbours,
                      const K& kernel, bool classify);
  /// du/dt of the flow at the current u into pore_rate_, from the step's coefficients;
  /// walls_current: wall_phi_ already holds the walls' phi of this u.
  void pore_flow_rates(const ParticleSet& particles, const NeighbourList& neighbours,
                       bool walls_current);
  /// Reads sph.soil.drained_walls into drained_walls_; throws InputError naming the key.
  void read_drained_walls(const core::Parameters& prm);
  /// sph.soil.drained_walls: the index of the first box that holds point b, or -1.
  int drained_wall_box(const double* b) const;
  /// Adds a flow sub-step of `step` s to the water balance: the rain taken in and the water
  /// that left through the drained walls (rain_taken_, drained_out_).
  void account_flow(const ParticleSet& particles, double step);
  /// The acceleration of the free-surface load sph.soil.surface_pressure into surcharge_acc_.
  void compute_surcharge(const ParticleSet& particles, const NeighbourList& neighbours);
  /// The drained surface's lattice calibration: the Shepard sums of the rows of a regular
  /// lattice below a flat free surface (drained_shepard_) at their distances (drained_depth_),
  /// and the Laplacian's lattice normalisation laplacian_norm_.
  void calibrate_drained_surface();
  void read_initial_stress(ParticleSet& particles) const;
  /// Field::pore_pressure from the file's dataset pore_pressure (soil particles in id order).
  void read_pore_pressure(ParticleSet& particles) const;
  /// u <- the file's pore_pressure_trigger, the total stress kept (the seepage trigger).
  void start_with_trigger_pore_pressure(ParticleSet& ps) const;
  /// per_particle values per soil particle of a dataset of the particle file, by particle
  /// index (the file holds them in id order; walls get 0). Throws InputError naming the file
  /// and dataset for a wrong size or a non-finite value.
  std::vector<double> read_particle_values(const ParticleSet& particles,
                                           const std::string& dataset,
                                           int per_particle = 1) const;
  /// sph.soil.residual_zone: sets the plastic strain of the particles in the zone (of materials
  /// with softening) to the end of their softening, and logs how many.
  void soften_residual_zone(ParticleSet& particles);
  /// Sets the K0 stress from the weight of the soil above each particle in its column of width
  /// dp: sigma_v = -g (sum_j above m_j + m_i / 2) / dp^(dim-1), sigma_h = K0 sigma_v with the
  /// K0 of the particle's material (stacked layers of different densities, sloping surfaces).
  void set_k0_stress(ParticleSet& particles) const;
  /// sph.soil.water_table: u = rho_w g (z_w - z) below the table, and the K0 state of
  /// set_k0_stress made effective (sigma'_v = sigma_v + u, sigma'_h = K0 sigma'_v).
  void set_water_table(ParticleSet& particles);
  /// Logs a warning naming the key when the initial stress lies outside the yield surface.
  void warn_inadmissible_initial_stress(const ParticleSet& particles);

  Environment env_;
  std::string source_file_;
  std::vector<SoilMaterial> materials_;  ///< indexed by a particle's material
  double strength_factor_;  ///< F of sph.soil.strength_factor (applied in the materials) [-]
  double c_p_;   ///< largest P-wave speed of the materials (time step) [m/s]
  InitialStress initial_stress_;
  std::string initial_stress_file_;
  double alpha_pi_, beta_pi_;  ///< artificial viscosity [-]
  bool artificial_stress_;
  double as_epsilon_;  ///< artificial stress epsilon [-]
  double as_eta_;      ///< artificial stress exponent eta [-]
  double w_dp_;        ///< W(dp) [1/m^dim]
  bool kernel_correction_;
  Wall wall_;
  /// wall_condition = rough: no slip, and a sliding particle's tangential wall reaction at least
  /// c' + tan(phi') times its normal one (SoilModule::momentum_with).
  bool rough_ = false;
  /// sph.soil.separation: tension and apex returns open the skeleton (Field::separation_strain),
  /// and a later compression closes the opening before the soil carries stress again.
  bool separation_ = false;
  /// Pore pressure of the particle file or the water table, carried with the particles:
  /// Field::stress is then the total stress and the law acts on sigma + u I
  /// (sph.soil.pore_pressure).
  PorePressure pore_ = PorePressure::none;
  bool has_water_table_ = false;  ///< sph.soil.water_table set
  double water_table_ = 0;        ///< its elevation z_w [m]
  double pore_time_ = 0;         ///< e-folding time tau of dissipating [s]
  double k_f_ = 0;               ///< pore fluid bulk modulus K_f of undrained [Pa]
  double rho_w_ = 1000;          ///< pore water density rho_w (consolidating) [kg/m3]
  bool drained_surface_ = true;  ///< the free surface is drained at u = 0 (consolidating)
  /// sph.soil.surface_pressure: a uniform load q on the body's free surface [Pa].
  double surface_pressure_ = 0;
  double surface_pore_pressure_ = 0;  ///< u_s the drained surface holds [Pa]
  std::vector<double> free_water_p_;  ///< free_water_pressure() [Pa]
  std::vector<unsigned char> free_water_on_;  ///< under_free_water()
  long free_water_surface_ = 0;        ///< drained surface particles under free water, last step
  std::vector<double> surcharge_acc_;  ///< its acceleration per particle [m/s2]
  std::vector<double> pore_rate_;      ///< du/dt of the flow per particle [Pa/s]
  std::vector<double> wall_phi_;  ///< phi = u - rho_w g . x of each wall particle's image [Pa]
  std::vector<unsigned char> wall_inside_;  ///< 1: the wall particle's image lies in the soil
  /// The flow's linear form at the step's positions: per list entry c_e [1/s] (from
  /// flow_offset_), per particle the diagonal [1/s] and the constant part [Pa/s].
  std::vector<std::size_t> flow_offset_;
  std::vector<double> flow_coef_, flow_diag_, flow_const_;
  std::vector<double> drained_shepard_, drained_depth_;  ///< calibrate_drained_surface [-, m]
  double drained_interior_ = 1;  ///< the lattice interior's Shepard sum [-]
  /// A material has a retention law: the flow then advances the water content theta of its
  /// particles and takes k_rel(psi) (soil_unsaturated.cc).
  bool unsaturated_ = false;
  double gamma_w_ = 9810;  ///< unit weight of the pore water rho_w |g| [N/m3]
  /// sph.soil.rainfall: the infiltration rate r on the free surface [m/s].
  double rainfall_ = 0;
  /// The second moment -sum_j V_j F_ij r^2 / (r^2 + eta^2) x_1^2 of the flow's Laplacian on the
  /// lattice (1 for the kernel integral with eta = 0): the flow's coefficients are divided by it
  /// (calibrate_drained_surface) [-].
  double laplacian_norm_ = 1;
  /// A material conducts anisotropically (k_v != k_h): the pair weights of the flow's Laplacian
  /// follow the direction of each pair against gravity (sph/anisotropic_darcy.h).
  bool anisotropic_ = false;
  AnisotropicWeight anisotropic_weight_;
  /// sph.soil.drained_walls: boxes [lo, hi] of wall surface points held at a total head [m]
  /// (WallBox::value).
  std::vector<WallBox> drained_walls_;
  std::vector<double> flow_theta_;  ///< theta of the unsaturated particles within a step [-]
  /// The water balance of the flow (2D: per metre of thickness): rain taken in since the
  /// start [m3] and the step's rain rate [m3/s]; per drained wall box and through the drained
  /// free surface, the water out since the start [m3] and the latest discharge [m3/s]. Per
  /// wall particle the drained box it lies in (-1: impermeable), found once per step; per
  /// particle and box its exchange with the drained walls in the rate's units; per particle
  /// the drained surface's part of its rate, surface_diag_ u + surface_const_; the particles
  /// next to a drained wall or under the drained surface (flow_boundary_, once per step).
  double rain_taken_ = 0, rain_rate_ = 0;
  std::vector<double> drained_out_, drain_discharge_;
  double surface_out_ = 0, surface_discharge_ = 0;
  std::vector<std::int32_t> wall_box_;
  std::vector<double> drain_rate_;
  std::vector<double> surface_diag_, surface_const_;
  std::vector<std::uint32_t> flow_boundary_;
  std::vector<double> rain_in_;     ///< rain each particle takes in, V_i times the rate's units
  std::vector<double> flow_kr_;     ///< k_rel of each particle at the step's u [-]
  bool kozeny_carman_ = false;      ///< a material's k follows its porosity (Kozeny-Carman)
  std::vector<double> flow_ks_;     ///< saturated k of each particle at the step's volume [m/s]
  /// Per wall particle: the soil particle nearest its image, whose reflection it stands for in
  /// the flow (soil_pore_flow.cc), or 0xffffffff.
  std::vector<std::uint32_t> flow_ghost_;
  const NeighbourList* flow_neighbours_ = nullptr;  ///< the step's list (configuration_rates)
  long flow_substeps_ = 0;       ///< flow sub-steps, all steps
  long flow_steps_ = 0;          ///< steps with flow
  long flow_substeps_max_ = 0;   ///< most flow sub-steps in one step
  double pore_largest_ = 0;      ///< largest |u| of the file [Pa]
  bool trigger_ = false;         ///< the runout starts with pore_pressure_trigger
  /// sph.soil.residual_zone: where the particles start fully softened (a failure trigger).
  enum class ResidualZone { none, all, plastic, saturated };
  ResidualZone residual_zone_ = ResidualZone::none;
  long residual_particles_ = 0;  ///< particles that started at their residual strength
  double xi_l_;                  ///< local damping coefficient xi_l [-]
  double c_d_;                   ///< viscous damping coefficient C_d [1/s]
  double dt_ = 0;                ///< time step of the current step (friction limiter) [s]
  double friction_time_ = 0;     ///< t_N of the friction walls' normal force [s]
  double mu_max_ = 0;            ///< max |mu_ij| of the last interaction [m/s]
  bool geometry_fresh_ = false;  ///< L_i and the wall normals belong to the current positions
  long plastic_updates_ = 0;
  /// Largest f / (|tr sigma| + sqrt(J2) + c) of the initial stress over the plastic materials
  /// (> 0: outside the yield surface) [-].
  double initial_yield_excess_ = -1e300;
  /// 1 where R_i != 0: the pair term f_ij^eta (R_i + R_j) is evaluated only where one of the
  /// two is non-zero (with c = 0 the principal stresses are rarely tensile, so this skips the
  /// kernel value and the power of almost every pair).
  std::vector<unsigned char> has_artificial_stress_;
  /// 1 for a wall particle of a slip wall with soil near its image (wall_velocity holds the
  /// image velocity), 0 otherwise.
  std::vector<unsigned char> has_image_;
  /// Friction walls, per wall particle: its friction force on its soil neighbours [N per unit
  /// thickness in 2D], and the sum of their weights W_iw m_i / rho_i it is shared by.
  std::vector<double> wall_friction_, wall_share_;
  /// Per particle sigma/rho^2 (xx, yy, xy) and rho, read by the 2D AVX2 momentum sum [Pa m6/kg2,
  /// kg/m3].
  std::vector<double> pair_record_;
  /// Per particle V = m / rho, read by the 2D AVX2 velocity gradient sum [m3].
  std::vector<double> volume_;
};

}  // namespace geohazard::sph
