#pragma once
/// Solute transport through a fixed (non-deformable) porous medium: its particles stand still
/// on the lattice and carry the concentration c (relative to the scene's reference c_0) and the
/// Darcy flux q of the pore water (docs/design.md, "Solute transport"). The equations below are
/// the saturated medium's; an unsaturated one (sph.transport.retention) stores the solute in
/// theta + rho_b K_d in place of n R_d, with v = q / theta and a flow that follows Richards'
/// equation (sph/transport_unsaturated.cc).
///
/// Advection-dispersion with linear sorption and first-order decay (of the dissolved and the
/// sorbed solute alike), in the mass balance of the solute per unit volume of the medium:
///   n R_d dc/dt = div(n D_h grad c) - div(q c) - lambda n R_d c,   R_d = 1 + rho_b K_d / n,
///   D_h = (alpha_T |v| + D*) I + (alpha_L - alpha_T) v v^T / |v|,  v = q / n,
/// with div q = 0 (steady flow). Pairs:
/// - dispersion: Brookshaw's sum with the pair weight of sph/dispersion_weight.h at the pair's
///   mean flux (symmetric: the pair exchanges what one gains and the other loses);
/// - advection: the flux 2 V_j (q_ij . x_ij) F_ij / lambda_1 c*_ij, q_ij the pair's mean flux,
///   lambda_1 the lattice moment of F x_1^2, and c*_ij the upwind particle's value reconstructed
///   to the pair's midpoint with its corrected gradient and van Leer's limiter (second order
///   where c is smooth, no new extremum where it is not); antisymmetric, so the solute is
///   conserved to round-off;
/// - decay: exact over a sub-step.
/// Time: explicit sub-steps (Shu & Osher's two-stage Runge-Kutta, which keeps the positivity
/// of each Euler stage) below the limit at which each stage is a weighted mean with positive
/// weights; the stage's step is the scene's CFL times that limit.
/// Walls: without a box a wall is impermeable, a plane of symmetry of c and q (it lends the
/// values at its mirror image); sph.transport.boundaries names boxes of wall particles that
/// hold a concentration: `fixed C` (c = C on the wall surface; inflowing water brings C) or
/// `open C` (inflowing water brings C, outflowing water leaves with the resident c, and no
/// dispersive flux crosses it).
/// The flow: a uniform Darcy flux (flow = uniform), or Darcy's law with a density and a
/// viscosity that follow c, solved for the freshwater head between walls held at heads, sea
/// levels and inflows (flow = darcy, sph/transport_flow.cc). Two-dimensional.

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <array>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "materials/retention.h"
#include "sph/dispersion_weight.h"
#include "sph/module.h"
#include "sph/wall_boxes.h"

namespace geohazard::sph {

struct FlowLaw;

/// The sparse LU of the flow's head equations (sph/transport_flow.cc).
using FlowSolver = Eigen::SparseLU<Eigen::SparseMatrix<double>, Eigen::COLAMDOrdering<int>>;

class TransportModule : public Module {
 public:
  static void declare_parameters(core::ParameterSchema& schema);
  TransportModule(const core::Parameters& prm, const Environment& env);
  ~TransportModule() override;

  const char* name() const override { return "transport"; }
  std::vector<Field> fields() const override;
  void initialize(ParticleSet& particles) override;
  void configuration_rates(ParticleSet& particles, const NeighbourList& neighbours) override;
  void update_configuration(ParticleSet& particles, double dt) override;
  void prepare(ParticleSet&, const NeighbourList&) override {}
  void interact(ParticleSet& particles, const NeighbourList& neighbours) override;
  double stable_time_step(const ParticleSet& particles) const override;
  void set_time(double t) override;
  nlohmann::json report() const override;
  double speed_limit() const override { return 1e300; }
  std::size_t bytes() const override;
  void check_particles(const ParticleSet& particles) const override;
  bool moves() const override { return false; }

  double porosity() const { return n_; }
  /// R_d = 1 + rho_b K_d / n [-].
  double retardation() const { return retardation_; }
  /// summary.csv: the solute in the medium, and the plume where c >= C_p
  /// (sph.transport.plume_concentration): its area and the bounds of its particles in x and z.
  std::vector<std::string> summary_columns() const override;
  void summary_values(const ParticleSet& particles, std::vector<double>& row) const override;
  /// Solute in the medium, sum_i V_i n R_d c_i [m3 (2D: m2) x c].
  double solute(const ParticleSet& particles) const;
  /// solute() at t = 0 (after a restart: at the restart, from which balance() counts).
  double initial_solute() const { return initial_solute_; }
  /// The solute that came in through the boxes, left through them and decayed since t = 0
  /// (same unit as solute()), and the net exchange with impermeable walls (0 but for
  /// round-off and walls whose particles are not the mirrors of the medium's).
  struct Balance {
    double in = 0, out = 0, decayed = 0, walls = 0;
  };
  const Balance& balance() const { return balance_; }
  /// Sub-steps per step of the last step, and the most of any step.
  int last_substeps() const { return last_substeps_; }
  int most_substeps() const { return most_substeps_; }
  /// sph.transport.retention is not none: the pores hold water and air above the phreatic
  /// surface, the flow is Richards' equation and the solute's storage follows theta.
  bool unsaturated() const { return unsaturated_; }
  /// The medium's pore water, sum_i V_i theta_i [m3 (2D: m2)], theta = n where saturated.
  double water(const ParticleSet& particles) const;
  /// The unsaturated flow's water since t = 0 (or the restart): in and out through the walls of
  /// heads and sea levels and in by the inflow boxes, and the net exchange with impermeable walls
  /// (0 but for round-off and walls that are not the medium's mirrors) [same unit as water()].
  struct WaterBalance {
    double in = 0, out = 0, walls = 0;
  };
  const WaterBalance& water_balance() const { return water_balance_; }
  /// Picard iterations of the last hydraulic sub-step and the most of any; the most hydraulic
  /// sub-steps of any step (unsaturated flow).
  int last_picard_iterations() const { return last_picard_; }
  int most_picard_iterations() const { return most_picard_; }
  int most_flow_substeps() const { return most_flow_substeps_; }

 private:
  void read_boxes(const core::Parameters& prm);
  void read_flow(const core::Parameters& prm);
  /// The concentration of each particle from the dataset 'concentration' of the particle file
  /// (NaN for the particles the file does not hold), empty without one; throws InputError
  /// naming the file, the dataset and the particle for a value outside [0, c_max()].
  std::vector<double> file_concentration(const ParticleSet& ps) const;
  /// The largest concentration the scene allows: 1 (c_0) when the density or the viscosity
  /// follows c (their laws are linear over [0, c_0]), unbounded otherwise.
  double c_max() const;
  /// The medium's particle nearest each point source; throws InputError when none lies within
  /// one spacing.
  std::vector<long> source_particles(const ParticleSet& ps) const;
  /// The heads over a step of dt [s] (0: steady), the pair fluxes (advect_) and the particles'
  /// Darcy flux (Field::darcy_flux).
  void solve_flow(ParticleSet& ps, double dt);
  /// The flow's law of the scene (sph/transport_flow_law.h).
  FlowLaw flow_law() const;
  /// The walls' boxes among the heads at time t, their concentrations and the inflow boxes'
  /// water and solute (source_, source_c_).
  void flow_walls(const ParticleSet& ps, double t);
  /// head_ from the head equations with the storage terms store_diag_ h_i = store_rhs_ + ... and
  /// the relative conductivities kr_ (empty: 1); reuse keeps the factors when the matrix is
  /// unchanged.
  void solve_heads(const ParticleSet& ps, bool reuse);
  /// advect_ and Field::darcy_flux at head_ (with kr_).
  void flow_fluxes(ParticleSet& ps);
  /// The water content theta(psi) [-] at the pressure head psi [m], with its capacity
  /// d theta / d psi [1/m] and k_rel.
  double water_content(double psi, double& capacity, double& k_rel) const;
  /// kr_ at head_ (and theta and its capacity, when the pointers are given).
  void relative_conductivities(const ParticleSet& ps, std::vector<double>* theta,
                               std::vector<double>* capacity);
  /// The steady unsaturated flow: Picard iterations on k_rel with an adaptive relaxation.
  void steady_unsaturated(ParticleSet& ps);
  /// Richards' equation in the mixed form over dt, in hydraulic sub-steps as Picard converges.
  void unsaturated_step(ParticleSet& ps, double dt);
  /// One backward-Euler sub-step of tau from theta_old, head_ starting at the old heads; false
  /// when Picard does not converge in picard_iterations.
  bool picard_step(const ParticleSet& ps, double tau, const std::vector<double>& theta_old);
  /// A hydraulic sub-step whose Picard iterations took at most this many lets the next double.
  int easy_iterations() const { return std::max(1, picard_iterations_ / 5); }
  /// Field::water_content (theta, or theta(psi) at head_ without it) and Field::saturation at
  /// head_.
  void write_water_state(ParticleSet& ps, const std::vector<double>* theta);
  /// The pair weights of the advection (flow = uniform) and of the dispersion from the
  /// particles' Darcy flux, and the positivity limit.
  void weights(const ParticleSet& ps);
  template <class K>
  void coefficients(const ParticleSet& ps, const NeighbourList& nl, const K& kernel);
  /// The index of the box of sph.transport.boundaries that holds the point where the segment
  /// from particle i to wall particle j crosses j's wall surface, -1 if none.
  int crossing_box(const double* x, const double* image, std::size_t i, std::uint32_t j) const;
  /// The transport rate of every moving particle at concentrations c (and the walls' values),
  /// and the boundary fluxes of that rate when flux is given.
  /// The rate is the solute's, d(V (theta + rho_b K_d) c)/dt [m3/s x c], with the decay of the
  /// storage store.
  void rates(const ParticleSet& ps, const std::vector<double>& c, const std::vector<double>& store,
             std::vector<double>& rate, Balance* flux);

  Environment env_;
  double n_, alpha_L_, alpha_T_, D_star_, rho_b_, K_d_, lambda_, rho_f_, c_initial_;
  double retardation_;
  double plume_c_ = 0.5;  ///< C_p of the plume's columns in summary.csv [-]
  std::array<double, 2> q_uniform_{};
  enum class Flow { uniform, darcy };
  Flow flow_ = Flow::uniform;
  double K0_ = 0, Ss_ = 0, rho_s_ = 0, mu0_ = 0, mu_s_ = 0;
  std::vector<WallBox> head_boxes_;     ///< sph.transport.heads: head H, sea Z, inflow Q
  std::vector<std::int32_t> head_box_;  ///< each wall's box among the heads, -1: none
  std::vector<double> head_;            ///< freshwater head of the solve [m] (work array)
  std::vector<double> wall_c_, image_c_;        ///< a wall's concentration and its image's
  std::vector<double> store_diag_, store_rhs_;  ///< the storage terms of the head equations
  bool unsaturated_ = false;
  materials::Retention retention_;
  double head_tolerance_ = 1e-6;  ///< Picard ends when no head changes by more [m]
  int picard_iterations_ = 50;
  double theta_step_ = 0.002;          ///< the most a hydraulic sub-step may change a theta [-]
  std::vector<double> kr_;             ///< k_rel of each particle in the last assembly (empty: 1)
  std::vector<double> storage_start_;  ///< V (theta + rho_b K_d) at the step's start [m3]
  bool flow_started_ = false;          ///< heads solved, or restored from a checkpoint
  WaterBalance water_balance_;
  int last_picard_ = 0, most_picard_ = 0, most_flow_substeps_ = 0;
  double flow_substep_ = 0;             ///< the last hydraulic sub-step that converged [s]
  std::vector<double> source_;          ///< water an inflow box brings to each particle [m3/s]
  std::vector<double> source_c_;        ///< with its solute [m3/s x c]
  long flow_solves_ = 0, factorizations_ = 0;
  bool flow_varies_ = false;  ///< the density, the viscosity or a head varies: a solve every step
  double time_ = 0;           ///< the step's start [s] (set_time)
  bool heads_vary_ = false;   ///< a head box follows a time series
  std::vector<std::int32_t> factored_head_box_;  ///< head_box_ of the factored matrix
  /// The factors of the head equations (Eigen::SparseLU, kept while the matrix is the same).
  std::unique_ptr<FlowSolver> solver_;
  int factored_n_ = -1;
  std::vector<double> factored_store_;  ///< store_diag_ of the factored matrix
  DispersionWeight weight_;
  double laplacian_norm_ = 1, gradient_norm_ = 1;

  struct PointSource {
    double x, y, rate;  ///< position [m], mass rate [c_0 m3/s per m]
    long particle;      ///< the medium's particle that takes it
  };
  std::vector<PointSource> point_sources_;
  /// sph.transport.boundaries: fixed C or open C (the value at the time of set_time).
  std::vector<WallBox> wall_boxes_;
  std::vector<unsigned char> box_fixed_;  ///< each box: fixed (1) or open (0)
  std::string source_file_;
  // The particle file's dataset 'concentration' (file order) and the file's particle count,
  // read once by file_concentration.
  mutable std::vector<double> file_c_;
  mutable std::size_t file_particles_ = 0;
  mutable bool file_read_ = false;

  // Set when the lists change (the particles stand still: once, unless another body's motion
  // re-sorts them).
  std::size_t built_ = 0, n_active_ = 0;
  std::vector<std::uint32_t> first_;    ///< entries of particle i: [first_[i], first_[i + 1])
  std::vector<std::uint32_t> other_;    ///< the neighbour j of each entry
  std::vector<double> conduct_;         ///< V_i V_j 2 |F_ij| r^2 / (r^2 + eta^2) / lambda [m2]
  std::vector<double> carry_;           ///< V_i 2 V_j F_ij / lambda_1 [m2]
  std::vector<double> volume_;          ///< V_i [m3]
  /// alpha_L = alpha_T: per entry, the pair weight of D_L / D_T = 1 times conduct_, which does
  /// not depend on the flow's direction (computed once) [m2]; empty otherwise.
  std::vector<double> isotropic_;
  std::vector<double> disperse_;        ///< V_i x the dispersive conductance of each entry [m3/s]
  std::vector<double> advect_;          ///< the water leaving i for j [m3/s]
  std::vector<double> grad_;            ///< V_j F_ij x_ij of each entry [1/m], 2 values
  std::vector<double> rel_;             ///< x_ij of each entry [m], 2 values
  std::vector<double> inverse_moment_;  ///< B_i^-1 of the corrected gradient, 3 values
  std::vector<double> storage_;         ///< V_i n R_d [m3]
  std::vector<std::int32_t> wall_box_;  ///< box of each wall particle, -1: impermeable
  /// Per entry with a wall: the box its segment's crossing of the wall surface lies in, -1:
  /// impermeable there (-1 for the entries of two particles of the medium).
  std::vector<std::int32_t> pair_box_;
  /// Per particle: a wall water crosses (1), an inflow box's wall (2), or neither (rates()).
  std::vector<unsigned char> crosses_;
  std::vector<std::uint32_t> image_first_, image_other_;  ///< a wall's image neighbours
  std::vector<double> image_weight_;
  std::vector<double> mirror_;  ///< each wall particle's mirror, 3 values (xx, yy, xy)
  double limit_ = 1e300;        ///< the step at which a stage stops being a positive mean [s]
  long clamped_pairs_ = 0;      ///< pairs whose D_L / D_T exceeded the weight's table
  bool stale_ = true;

  // Work arrays of a step.
  std::vector<double> c0_, c1_, rate_, gradient_, cD_, cA_, store_a_, store_b_;
  Balance balance_;
  double initial_solute_ = 0;  ///< at t = 0, or at the restart a run continues from
  bool initialized_ = false;
  bool restarted_ = false;  ///< the run continues from a checkpoint
  int last_substeps_ = 0, most_substeps_ = 0;
};

}  // namespace geohazard::sph
