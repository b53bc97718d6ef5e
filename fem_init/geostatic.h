#pragma once
/// Geostatic initial stress of a site in plane strain: the K0 procedure for level ground, or
/// elastic gravity loading, div(sigma' - p I) + rho g = 0, with the effective stress principle
/// sigma = sigma' - p I (tension positive, p positive in compression). Stage class in the style
/// of the deal.II tutorials (step-8, step-40): run() calls the verbs in the order they happen.
///
/// Quadrature-point fields are stored per active cell: index active_cell_index * n_q + q.

#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/trilinos_sparse_matrix.h>
#include <deal.II/lac/trilinos_vector.h>

#include <array>
#include <map>
#include <vector>

#include "fem_init/settings.h"
#include "fem_init/strength_reduction.h"

namespace geohazard::fem_init {

/// Integral measures of the geostatic fields, summed over all MPI ranks.
struct GeostaticSummary {
  double area = 0;                 ///< [m^2]
  double displacement_l2 = 0;      ///< ||u||_L2 [m^2]
  double max_displacement = 0;     ///< max nodal |u_i| [m]
  std::array<double, 4> stress_integral{};  ///< integral of sigma'_xx, yy, zz, xy [Pa m^2]
  double pore_pressure_integral = 0;        ///< integral of p [Pa m^2]
  unsigned cg_iterations = 0;
  /// Wall times of the elastic solve [s]: set-up (dofs, constraints, sparsity), assembly, AMG
  /// set-up, CG, stresses.
  double setup_seconds = 0, assembly_seconds = 0, amg_seconds = 0, cg_seconds = 0,
         stress_seconds = 0;
  bool plastic = false;             ///< elasto-plastic gravity loading (Newton)
  unsigned load_increments = 0;     ///< converged load increments (plastic)
  unsigned newton_iterations = 0;   ///< all increments (plastic)
  unsigned step_cuts = 0;           ///< halved increments (plastic)
  unsigned cycles = 0;              ///< increments given up on a residual cycle (plastic)
  double yielding_share = 0;        ///< share of quadrature points on the yield surface [-]
  std::size_t n_cells = 0;
  std::size_t n_dofs = 0;
};

class Geostatic {
 public:
  /// materials and supports are keyed by material id and boundary id of tria. For the K0
  /// procedure, checks that the ground is level (horizontal layers, flat surface) and throws
  /// core::InputError otherwise.
  Geostatic(const dealii::parallel::distributed::Triangulation<2>& tria,
            const FemSettings& settings, std::map<unsigned, MaterialProperties> materials,
            std::map<unsigned, Support> supports);

  /// Pore pressure p [Pa] at the quadrature points (layout of the class comment); zero if
  /// never set.
  void set_pore_pressure(std::vector<double> p);
  /// Runs the procedure of settings.method: the K0 procedure, elastic gravity loading, or
  /// elasto-plastic gravity loading when a material has a plastic model (elastoplastic.h).
  void run();
  /// Strength reduction on the geostatic problem (strength_reduction.h); keeps the fields of
  /// run() and stores the mechanism of the stable trial nearest to failure.
  FactorOfSafety factor_of_safety();

  const dealii::DoFHandler<2>& dof_handler() const { return dof_handler_; }
  /// Displacement [m] with ghost entries (zero after the K0 procedure).
  const dealii::TrilinosWrappers::MPI::Vector& displacement() const { return displacement_; }
  const dealii::Quadrature<2>& quadrature() const { return quadrature_; }
  /// Effective stress sigma'_xx, yy, zz, xy [Pa] at the quadrature points.
  const std::vector<std::array<double, 4>>& effective_stress() const { return stress_; }
  const std::vector<double>& pore_pressure() const { return pore_pressure_; }
  /// Accumulated deviatoric plastic strain eps_p [-] at the quadrature points (empty after an
  /// elastic solve or the K0 procedure).
  const std::vector<double>& plastic_strain() const { return plastic_strain_; }
  /// Mechanism of the strength reduction (empty before factor_of_safety()): displacement [m]
  /// and eps_p [-] of the stable trial with the largest F.
  const dealii::TrilinosWrappers::MPI::Vector& mechanism_displacement() const {
    return mechanism_displacement_;
  }
  const std::vector<double>& mechanism_plastic_strain() const { return mechanism_strain_; }
  const GeostaticSummary& summary() const { return summary_; }

 private:
  void setup_system();
  void assemble_system();
  void solve();
  void compute_stresses();
  void find_layers();
  void k0_procedure();
  void plastic_loading();
  void summarise();
  const MaterialProperties& material(unsigned id) const;

  const dealii::parallel::distributed::Triangulation<2>& tria_;
  FemSettings settings_;
  std::map<unsigned, MaterialProperties> materials_;
  std::map<unsigned, Support> supports_;
  MPI_Comm comm_;
  dealii::FESystem<2> fe_;
  dealii::DoFHandler<2> dof_handler_;
  dealii::QGauss<2> quadrature_;
  dealii::IndexSet owned_, relevant_;
  dealii::AffineConstraints<double> constraints_;
  dealii::TrilinosWrappers::SparseMatrix system_matrix_;
  dealii::TrilinosWrappers::MPI::Vector system_rhs_, displacement_;
  std::vector<std::array<double, 4>> stress_;
  std::vector<double> pore_pressure_;
  std::vector<double> plastic_strain_, mechanism_strain_;
  dealii::TrilinosWrappers::MPI::Vector mechanism_displacement_;
  std::vector<unsigned> bands_;  ///< material ids of the layers, top first (K0 procedure)
  std::vector<double> band_bottom_, band_top_;  ///< elevation range of each material id [m]
  GeostaticSummary summary_;
};

}  // namespace geohazard::fem_init
