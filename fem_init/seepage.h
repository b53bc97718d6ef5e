#pragma once
/// Steady saturated-unsaturated seepage in a vertical section: the steady Richards equation in
/// total head h = psi + y,
///   div( k_rel(psi) K grad h ) = 0,   K = diag(k_h, k_v),
/// with van Genuchten-Mualem k_rel (materials/van_genuchten.h), fixed head, prescribed inflow
/// (rainfall), no flow, and seepage faces: a seepage-face node holds psi = 0 while water leaves
/// through it and is released when the computed flux would enter (Signorini switching, Neuman
/// 1973). The phreatic surface psi = 0 follows from the steep drop of k_rel above it, so
/// unconfined flow needs no moving mesh (saturated-unsaturated approach, PLAXIS' way).
/// Newton's method with the exact Jacobian (the k_rel'(psi) term makes it unsymmetric: GMRES
/// with AMG) and a backtracking line search on the residual norm, once under-relaxed Picard
/// iterations (CG with AMG) have brought the head near the solution; or Picard alone. Both start from a fully saturated body, so
/// the first iterate is the saturated (Laplace) solution, and a scene without an unsaturated
/// zone converges at the next check.

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/vector.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <array>
#include <map>
#include <string>
#include <vector>

#include "fem_init/settings.h"

namespace geohazard::fem_init {

/// Results of the seepage solve, summed over all MPI ranks.
struct SeepageSummary {
  bool newton = true;       ///< Newton's method, else Picard
  unsigned iterations = 0;  ///< nonlinear iterations (steady and within pseudo-time steps)
  unsigned time_steps = 0;  ///< pseudo-time steps of the transient march (0: not needed)
  unsigned newton_steps = 0;      ///< iterations that took a Newton step (the rest: Picard)
  unsigned line_search_cuts = 0;  ///< halvings of Newton steps, all iterations
  double last_change = 0;  ///< max |dh| of the last iteration / head range [-]
  /// Net inflow through each named boundary [m^2/s per m of section]: head and seepage
  /// boundaries from the nodal reactions (conservative), flux boundaries from their data.
  std::map<std::string, double> inflow;
  double seepage_face_length = 0;  ///< wetted length of the seepage faces [m]
  double seepage_exit_height = 0;  ///< highest wetted point of the seepage faces [m]
  std::size_t n_dofs = 0;
  unsigned cg_iterations = 0;  ///< Krylov iterations of the last linear solve
};

class Seepage {
 public:
  /// materials keyed by material id; boundaries and names keyed by boundary id.
  Seepage(const dealii::parallel::distributed::Triangulation<2>& tria, const FemSettings& settings,
          std::map<unsigned, MaterialProperties> materials,
          std::map<unsigned, HydraulicBoundary> boundaries, std::map<unsigned, std::string> names);

  void run();

  const dealii::DoFHandler<2>& dof_handler() const { return dof_handler_; }
  /// Total head h [m], with ghost entries.
  const dealii::TrilinosWrappers::MPI::Vector& head() const { return head_; }
  /// Pore pressure for Bishop's effective stress, chi p = S(psi) rho_w g psi [Pa] (suction
  /// negative), at the points of quadrature in each active cell (index cell * n_q + q).
  std::vector<double> pore_pressure(const dealii::Quadrature<2>& quadrature) const;
  /// Degree of saturation S [-] at the same points.
  std::vector<double> saturation(const dealii::Quadrature<2>& quadrature) const;
  /// Saturation S [-] and pressure head psi [m] averaged over each active cell.
  void cell_fields(std::vector<double>& saturation, std::vector<double>& pressure_head) const;
  const SeepageSummary& summary() const { return summary_; }
  /// x, y [m] and h [m] of each locally owned node.
  std::vector<double> nodal_heads() const;
  /// The phreatic surface: the points where psi = 0 crosses a mesh edge, from all ranks,
  /// sorted by x (on rank 0; empty on the others).
  std::vector<std::array<double, 2>> phreatic_line() const;

 private:
  void setup_system();
  /// The nonlinear loop: Picard steps, and Newton steps near the solution if newton (from the
  /// start if start_near), at most max_it of them, until the head change falls below tol of
  /// the head range with the seepage faces settled; false if it does not.
  bool iterate(bool newton, unsigned max_it, double tol, bool start_near = false);
  /// Transient flow from head_ in growing backward-Euler steps (Newton) until the head no
  /// longer changes; false if it does not settle in max_steps steps.
  bool march_to_steady(unsigned max_steps);
  /// head_ of a body saturated at the highest prescribed head, seepage faces wet below it.
  void saturated_start();
  /// Builds the constraints for the current seepage faces and applies them to head_; owned
  /// receives the constrained head (owned entries).
  void constrain_head(dealii::TrilinosWrappers::MPI::Vector& owned);
  /// The storage term of a pseudo-time step (pseudo_dt_ > 0) into the cell's Newton system.
  void add_storage(const dealii::DoFHandler<2>::active_cell_iterator& cell,
                   const dealii::FEValues<2>& fv, const MaterialProperties& m,
                   dealii::Vector<double>& h, dealii::Vector<double>& h_old,
                   dealii::FullMatrix<double>& cell_matrix, dealii::Vector<double>& cell_rhs) const;
  /// One Picard step from head_, under-relaxed by omega; returns max |dh| / head range.
  double picard_step(double omega);
  /// One Newton step with line search from head_; false (head_ unchanged) if it fails.
  bool newton_step(double& change);
  /// constraints_: prescribed heads, wet seepage-face nodes (h = y) and hanging nodes;
  /// zero_constraints_: the same lines, homogeneous (for Newton updates).
  void make_constraints();
  /// Newton system at head_: Jacobian into system_matrix_ (if with_matrix) and -R into
  /// system_rhs_, both condensed with zero_constraints_; returns |R| over the free dofs.
  double assemble_newton(bool with_matrix);
  /// The Picard matrix with k_rel(kr_head); with_constraints false: the nodal reactions
  /// A h - b of reaction_head without constraints into residual_.
  void assemble_system(bool with_constraints,
                       const dealii::TrilinosWrappers::MPI::Vector& kr_head,
                       const dealii::TrilinosWrappers::MPI::Vector& reaction_head);
  void solve();
  /// Solves system_matrix_ x = system_rhs_ (CG if symmetric, else GMRES; AMG); x is owned.
  void solve_linear(dealii::TrilinosWrappers::MPI::Vector& x, bool symmetric);
  /// Dries wet seepage-face nodes with inflow, wets dry ones with positive pressure; true if any
  /// node switched.
  bool update_seepage_faces(const dealii::TrilinosWrappers::MPI::Vector& kr_head);
  void compute_inflow();
  /// Adds the prescribed inflow (rainfall) of the cell's flux faces to cell_rhs.
  void add_inflow(const dealii::DoFHandler<2>::active_cell_iterator& cell,
                  dealii::FEFaceValues<2>& ffv, dealii::Vector<double>& cell_rhs) const;
  /// f(retention, psi) at the points of quadrature in each locally owned cell (index cell *
  /// n_q + q), 0 elsewhere.
  template <typename F>
  std::vector<double> at_points(const dealii::Quadrature<2>& quadrature, F f) const;
  const MaterialProperties& material(unsigned id) const;

  const dealii::parallel::distributed::Triangulation<2>& tria_;
  FemSettings settings_;
  std::map<unsigned, MaterialProperties> materials_;
  std::map<unsigned, HydraulicBoundary> boundaries_;
  std::map<unsigned, std::string> names_;
  MPI_Comm comm_;
  dealii::FE_Q<2> fe_;
  dealii::DoFHandler<2> dof_handler_;
  dealii::QGauss<2> quadrature_;
  dealii::IndexSet owned_, relevant_;
  dealii::AffineConstraints<double> constraints_, zero_constraints_;
  dealii::TrilinosWrappers::SparseMatrix system_matrix_;
  dealii::TrilinosWrappers::MPI::Vector system_rhs_, head_, residual_;
  /// Seepage-face dofs (locally relevant) with their elevation y [m] and wet flag.
  std::map<dealii::types::global_dof_index, std::pair<double, bool>> face_nodes_;
  double head_range_ = 1;
  /// Pseudo-time step [s] of the transient march (0: steady) and the head at its start.
  double pseudo_dt_ = 0;
  dealii::TrilinosWrappers::MPI::Vector head_old_;
  SeepageSummary summary_;
};

}  // namespace geohazard::fem_init
