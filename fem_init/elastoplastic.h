#pragma once
/// Elasto-plastic gravity loading in plane strain: div(sigma' - p I) + lambda rho g = 0 with the
/// effective stress sigma' from the laws of materials/ (Mohr-Coulomb, Drucker-Prager, elastic),
/// the load factor lambda raised from 0 to 1 in increments, each solved by Newton's method with
/// the consistent tangent of the return mapping and a backtracking line search. An increment
/// whose iterations do not converge is halved; after fem.plasticity.max_step_cuts halvings the
/// loading has failed, which is how strength reduction recognises collapse (Griffiths & Lane
/// 1999). The tangent is unsymmetric for non-associated flow (psi < phi), so the linear systems
/// go to a sparse direct solver (Trilinos Amesos, KLU).
///
/// Small strain, no spin: the geostatic state carries no rotation of the material. The pore
/// pressure p (positive in compression) rises with lambda, like the weight.

#include <deal.II/base/index_set.h>
#include <deal.II/base/quadrature.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "fem_init/residual_history.h"
#include "fem_init/settings.h"
#include "materials/mohr_coulomb.h"

namespace geohazard::fem_init {

/// What a loading did.
struct LoadingResult {
  bool converged = false;      ///< gravity fully applied
  double load_fraction = 0;    ///< lambda of the last converged increment [-]
  unsigned increments = 0;     ///< converged increments
  unsigned iterations = 0;     ///< Newton iterations, all increments
  unsigned step_cuts = 0;      ///< halvings of increments
  /// Increments given up before max_iterations because their residuals repeated exactly.
  unsigned cycles = 0;
  double max_displacement = 0; ///< max nodal |u_i| of the last converged state [m]
  double yielding_share = 0;   ///< share of quadrature points on the yield surface [-]
  /// Current stiffness parameter of the last converged increment (Bergan et al. 1978):
  /// S_p = (|du_1| / dlambda_1) / (|du_k| / dlambda_k), l2 norms; 1 while the response is
  /// linear, tending to 0 as the loading approaches a mechanism [-].
  double stiffness_ratio = 1;
  std::string failure;         ///< why it stopped, when not converged
};

class ElastoPlasticLoading {
 public:
  /// dof and constraints (homogeneous supports) as the elastic geostatic solve sets them up;
  /// materials keyed by material id; pore_pressure [Pa] at the quadrature points in the
  /// layout of Geostatic (active_cell_index * n_q + q).
  ElastoPlasticLoading(const dealii::DoFHandler<2>& dof,
                       const dealii::AffineConstraints<double>& constraints,
                       const dealii::Quadrature<2>& quadrature,
                       const std::map<unsigned, MaterialProperties>& materials,
                       const FemSettings& settings, const std::vector<double>& pore_pressure);
  ~ElastoPlasticLoading();

  /// Gravity loading from the stress-free state with c' and tan(phi') of every plastic material
  /// divided by strength_factor (1: the strength of the scene). With min_stiffness_ratio > 0
  /// the loading stops at the first converged increment whose stiffness ratio S_p falls below
  /// it (a mechanism: strength reduction needs no more of it), with the reason in failure.
  LoadingResult load(double strength_factor, double min_stiffness_ratio = 0);

  /// State at the quadrature points after the last converged increment (locally owned cells).
  const std::vector<materials::PlasticState>& states() const { return states_; }
  /// Displacement [m] of the last converged increment, with ghost entries.
  const dealii::TrilinosWrappers::MPI::Vector& displacement() const { return u_; }
  /// Per quadrature point: 1 where the last converged increment was plastic.
  const std::vector<unsigned char>& yielded() const { return yielded_; }

 private:
  /// The law of one material: a plastic model, or Hooke's law.
  struct PointLaw {
    materials::Elasticity elasticity;
    std::optional<materials::MohrCoulomb> mohr_coulomb;
    std::optional<materials::DruckerPrager> drucker_prager;
    /// Updates state by d_eps; writes the tangent if given; true if the point yields.
    bool update(materials::PlasticState& state, const materials::Tensor2& d_eps,
                materials::Tangent* tangent) const;
  };
  void build_laws(double strength_factor);
  /// Stresses at u_ + du_ from the converged states, the residual (returned as its norm) and,
  /// if with_matrix, the tangent stiffness.
  double assemble(double load, bool with_matrix);
  /// Constitutive update of every locally owned point from strain_ (OpenMP).
  void update_points(bool with_matrix);
  /// Newton iterations of one increment to load, starting from predictor times the last
  /// converged increment; true when converged. Counts its iterations, and an increment given up
  /// on a residual cycle, in result.
  bool solve_increment(double load, double predictor, LoadingResult& result);

  const dealii::DoFHandler<2>& dof_;
  const dealii::AffineConstraints<double>& constraints_;
  const dealii::Quadrature<2>& quadrature_;
  const std::map<unsigned, MaterialProperties>& materials_;
  const FemSettings& settings_;
  const std::vector<double>& pore_pressure_;
  MPI_Comm comm_;
  dealii::IndexSet owned_, relevant_;
  std::map<unsigned, PointLaw> laws_;
  dealii::TrilinosWrappers::SparseMatrix matrix_;
  dealii::TrilinosWrappers::MPI::Vector residual_, delta_, du_owned_, u_owned_, last_du_;
  dealii::TrilinosWrappers::MPI::Vector u_, du_;  ///< ghosted
  std::vector<materials::PlasticState> states_, trial_;
  std::vector<std::size_t> points_;           ///< quadrature points of locally owned cells
  std::vector<const PointLaw*> point_law_;    ///< per quadrature point
  std::vector<Eigen::Vector3d> strain_;       ///< increment eps_xx, eps_yy, eps_xy [-]
  std::vector<Eigen::Matrix3d> tangent_;      ///< plane-strain tangent (xx, yy, xy) [Pa]
  std::vector<unsigned char> yielding_;  ///< per quadrature point, of the trial states
  std::vector<unsigned char> yielded_;   ///< per quadrature point, of the converged states
  double load_norm_ = 0;                 ///< |external load| at lambda = 1
};

}  // namespace geohazard::fem_init
