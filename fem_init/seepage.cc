#include "fem_init/seepage.h"

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_gmres.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/lac/trilinos_solver.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/log.h"
#include "core/progress.h"

namespace geohazard::fem_init {

using namespace dealii;
using Type = HydraulicBoundary::Type;

Seepage::Seepage(const parallel::distributed::Triangulation<2>& tria, const FemSettings& settings,
                 std::map<unsigned, MaterialProperties> materials,
                 std::map<unsigned, HydraulicBoundary> boundaries,
                 std::map<unsigned, std::string> names)
    : tria_(tria),
      settings_(settings),
      materials_(std::move(materials)),
      boundaries_(std::move(boundaries)),
      names_(std::move(names)),
      comm_(tria.get_communicator()),
      fe_(1),
      dof_handler_(tria),
      quadrature_(2) {}

const MaterialProperties& Seepage::material(unsigned id) const { return materials_.at(id); }

void Seepage::run() {
  setup_system();
  summary_.newton = settings_.seepage.method != SeepageMethod::picard;
  const unsigned budget = static_cast<unsigned>(settings_.seepage.max_iterations);
  const double tol = settings_.seepage.tolerance;
  const bool direct = settings_.seepage.method != SeepageMethod::transient;
  if (!direct || !iterate(summary_.newton, budget, tol)) {
    // Rain on dry soil and strong conductivity contrasts defeat the steady iterations: Picard
    // swings between a dry and a wet body. The steady state is then reached as the end of the
    // transient flow from a hydrostatic start (march_to_steady), and finished by the steady
    // Newton iterations.
    if (direct)
      core::Log::info("seepage: the steady iterations did not converge in " +
                      std::to_string(budget) + "; marching the transient flow to the steady state");
    saturated_start();
    if (!march_to_steady(budget) || !iterate(true, budget, tol, true)) {
      std::ostringstream s;
      s << "seepage: neither the steady iterations nor the transient march converged ("
        << summary_.iterations << " iterations, " << summary_.time_steps
        << " pseudo-time steps, last head change " << summary_.last_change
        << " of the head range, target " << tol << "); raise fem.seepage.max_iterations";
      throw core::NumericalError(s.str());
    }
  }
  compute_inflow();
}

bool Seepage::march_to_steady(unsigned max_steps) {
  // Backward-Euler steps of the transient Richards equation in mixed form with a lumped
  // storage, S(psi) dh/dt + c_min: mass-conservative and monotone (Celia et al. 1990), each
  // solved by Newton. The step grows when Newton converges quickly, is cut on failure, and the
  // march ends when a step of at least 1e3 times the starting one changes the head by less
  // than 1e-6 of the range.
  constexpr double dt0 = 1e3;        // [s]
  constexpr double step_tol = 1e-7;  // Newton stop within a step: head change / range
  constexpr unsigned max_newton = 10;
  double dt = dt0;
  TrilinosWrappers::MPI::Vector start(owned_, comm_), change(owned_, comm_);
  for (unsigned step = 0; step < max_steps; ++step) {
    constrain_head(start);
    head_old_ = start;
    pseudo_dt_ = dt;
    unsigned k = 0;
    bool ok = false;
    for (; k < max_newton; ++k) {
      double dh = 0;
      if (!newton_step(dh)) break;
      ++summary_.iterations;
      if (dh < step_tol) {
        ok = true;
        break;
      }
    }
    pseudo_dt_ = 0;
    if (!ok) {
      head_ = start;
      dt *= 0.25;
      core::Log::detail("seepage pseudo-time step " + std::to_string(step + 1) + ": cut to " +
                        std::to_string(dt) + " s");
      if (dt < 1e-6 * dt0) return false;
      continue;
    }
    ++summary_.time_steps;
    update_seepage_faces(head_);
    change = head_;
    change -= start;
    const double dh = change.linfty_norm() / head_range_;
    summary_.last_change = dh;
    core::Log::detail("seepage pseudo-time step " + std::to_string(step + 1) + ": dt " +
                      std::to_string(dt) + " s, " + std::to_string(k + 1) +
                      " Newton iterations, head change / range " + std::to_string(dh));
    if (dh < 1e-6 && dt >= 1e3 * dt0) return true;
    if (k < 4) dt *= 4;
    else if (k < 7) dt *= 2;
  }
  return false;
}

double Seepage::picard_step(double omega) {
  TrilinosWrappers::MPI::Vector previous(owned_, comm_);
  previous = head_;
  assemble_system(true, head_, head_);
  solve();  // the new head into head_
  // h <- h_old + omega (h_new - h_old), constrained values exactly.
  TrilinosWrappers::MPI::Vector change(owned_, comm_);
  change = head_;
  change -= previous;
  TrilinosWrappers::MPI::Vector relaxed(previous);
  relaxed.add(omega, change);
  constraints_.distribute(relaxed);
  head_ = relaxed;
  return change.linfty_norm() / head_range_;
}

bool Seepage::newton_step(double& change) {
  constexpr int max_cuts = 8;  // step lengths 1 ... 1/256
  TrilinosWrappers::MPI::Vector start(owned_, comm_), delta(owned_, comm_), trial(owned_, comm_);
  start = head_;
  const double r0 = assemble_newton(true);
  try {
    solve_linear(delta, false);
  } catch (const core::NumericalError&) {
    return false;  // a Jacobian far from the solution can be near singular
  }
  zero_constraints_.distribute(delta);
  // Backtracking: the first step length that lowers |R| (Armijo, c = 1e-4).
  double alpha = 1;
  for (int cut = 0; cut <= max_cuts; ++cut) {
    trial = start;
    trial.add(alpha, delta);
    head_ = trial;
    if (r0 == 0 || assemble_newton(false) <= (1.0 - 1e-4 * alpha) * r0) {
      change = alpha * delta.linfty_norm() / head_range_;
      core::Log::detail("seepage Newton step: |R| " + std::to_string(r0) + ", length " +
                        std::to_string(alpha) + ", head change / range " +
                        std::to_string(change));
      return true;
    }
    alpha *= 0.5;
    ++summary_.line_search_cuts;
  }
  head_ = start;
  return false;
}

bool Seepage::iterate(bool newton, unsigned max_it, double tol, bool start_near) {
  // Newton's basin for the steep k_rel of a phreatic surface is small: Picard steps bring the
  // head near the solution (and settle the seepage faces), then Newton converges in a few
  // steps; a Newton step that fails (no descent, or a singular Jacobian) falls back to Picard.
  constexpr double newton_switch = 1e-2;  // head change / range below which Newton takes over
  bool converged = false, near = start_near;
  // Picard under-relaxation: halved when a step does not shrink the change (an oscillation
  // between the wet and dry sides of a steep k_rel), regrown towards fem.seepage.relaxation.
  double omega = settings_.seepage.relaxation, previous = 1e300;
  unsigned it = 0;
  for (; it < max_it; ++it) {
    TrilinosWrappers::MPI::Vector constrained(owned_, comm_);
    constrain_head(constrained);
    double dh = 0;
    const bool took_newton = newton && near && newton_step(dh);
    if (took_newton)
      ++summary_.newton_steps;
    else {
      dh = picard_step(omega);
      core::Log::detail("seepage Picard step " + std::to_string(it + 1) + ": relaxation " +
                        std::to_string(omega) + ", head change / range " + std::to_string(dh));
      omega = dh > 0.9 * previous ? std::max(0.05, 0.5 * omega)
                                  : std::min(settings_.seepage.relaxation, 1.25 * omega);
      previous = dh;
    }
    const bool switched = update_seepage_faces(head_);
    summary_.last_change = dh;
    near = dh < newton_switch && !switched;
    if (dh < tol && !switched) {
      converged = true;
      ++it;
      break;
    }
  }
  summary_.iterations += it;
  return converged;
}

void Seepage::setup_system() {
  dof_handler_.distribute_dofs(fe_);
  owned_ = dof_handler_.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler_, relevant_);
  head_.reinit(owned_, relevant_, comm_);
  head_old_.reinit(owned_, relevant_, comm_);
  system_rhs_.reinit(owned_, comm_);
  residual_.reinit(owned_, comm_);
  summary_.n_dofs = dof_handler_.n_dofs();

  double h_max = -1e300, h_min = 1e300;
  for (const auto& [id, b] : boundaries_)
    if (b.type == Type::head) {
      h_max = std::max(h_max, b.value);
      h_min = std::min(h_min, b.value);
    }
  head_range_ = std::max(h_max - h_min, 1.0);

  face_nodes_.clear();
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (cell->is_artificial()) continue;
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary()) continue;
      const auto b = boundaries_.find(face->boundary_id());
      if (b == boundaries_.end() || b->second.type != Type::seepage_face) continue;
      for (unsigned v = 0; v < 2; ++v) {
        const double y = face->vertex(v)[1];
        face_nodes_[face->vertex_dof_index(v, 0)] = {y, false};  // wet flag: saturated_start
      }
    }
  }

  saturated_start();

  DynamicSparsityPattern dsp(relevant_);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp);
  SparsityTools::distribute_sparsity_pattern(dsp, owned_, comm_, relevant_);
  system_matrix_.reinit(owned_, owned_, dsp, comm_);
}

void Seepage::saturated_start() {
  // Saturated at the highest prescribed head (hydrostatic above it): seepage faces wet below it.
  double h_max = -1e300;
  for (const auto& [id, b] : boundaries_)
    if (b.type == Type::head) h_max = std::max(h_max, b.value);
  TrilinosWrappers::MPI::Vector start(owned_, comm_);
  start = h_max;
  head_ = start;
  for (auto& [dof, node] : face_nodes_) node.second = node.first < h_max;
}

void Seepage::constrain_head(TrilinosWrappers::MPI::Vector& owned) {
  make_constraints();
  owned = head_;
  constraints_.distribute(owned);  // prescribed heads and wet faces into the iterate
  head_ = owned;
}

void Seepage::make_constraints() {
  constraints_.clear();
  constraints_.reinit(relevant_);
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints_);
  for (const auto& [id, b] : boundaries_)
    if (b.type == Type::head)
      VectorTools::interpolate_boundary_values(dof_handler_, id,
                                               Functions::ConstantFunction<2>(b.value),
                                               constraints_);
  for (const auto& [dof, node] : face_nodes_)
    if (node.second && !constraints_.is_constrained(dof)) {
      constraints_.add_line(dof);
      constraints_.set_inhomogeneity(dof, node.first);  // psi = 0: h = y
    }
  constraints_.close();
  zero_constraints_.clear();
  zero_constraints_.reinit(relevant_);
  DoFTools::make_hanging_node_constraints(dof_handler_, zero_constraints_);
  for (const auto& line : constraints_.get_lines())
    if (!zero_constraints_.is_constrained(line.index)) zero_constraints_.add_line(line.index);
  zero_constraints_.close();
}

double Seepage::assemble_newton(bool with_matrix) {
  FEValues<2> fv(fe_, quadrature_,
                 update_values | update_gradients | update_quadrature_points | update_JxW_values);
  const QGauss<1> face_quadrature(2);
  FEFaceValues<2> ffv(fe_, face_quadrature, update_values | update_JxW_values);
  const unsigned n_dofs = fe_.n_dofs_per_cell(), n_q = quadrature_.size();
  FullMatrix<double> cell_matrix(n_dofs, n_dofs);
  Vector<double> cell_rhs(n_dofs);
  std::vector<types::global_dof_index> dofs(n_dofs);
  std::vector<double> h(n_q);
  std::vector<Tensor<1, 2>> grad_h(n_q);
  Vector<double> node_h(n_dofs), node_h_old(n_dofs);
  if (with_matrix) system_matrix_ = 0;
  system_rhs_ = 0;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    fv.get_function_values(head_, h);
    fv.get_function_gradients(head_, grad_h);
    const MaterialProperties& m = material(cell->material_id());
    cell_matrix = 0;
    cell_rhs = 0;
    for (unsigned q = 0; q < n_q; ++q) {
      const double psi = h[q] - fv.quadrature_point(q)[1];
      const materials::RetentionState r = m.retention.state(psi);
      const double kr = r.k_rel, dkr = r.dk_rel;
      // Darcy flux -q = k_rel K grad h and its derivative d(-q)/dh = k_rel' K grad h.
      Tensor<1, 2> flux, dflux;
      flux[0] = kr * m.k_h * grad_h[q][0];
      flux[1] = kr * m.k_v * grad_h[q][1];
      dflux[0] = dkr * m.k_h * grad_h[q][0];
      dflux[1] = dkr * m.k_v * grad_h[q][1];
      const double w = fv.JxW(q);
      for (unsigned i = 0; i < n_dofs; ++i) {
        const Tensor<1, 2> gi = fv.shape_grad(i, q);
        cell_rhs(i) -= (gi * flux) * w;
        if (!with_matrix) continue;
        for (unsigned j = 0; j < n_dofs; ++j) {
          const Tensor<1, 2> gj = fv.shape_grad(j, q);
          cell_matrix(i, j) += (kr * (m.k_h * gi[0] * gj[0] + m.k_v * gi[1] * gj[1]) +
                                (gi * dflux) * fv.shape_value(j, q)) * w;
        }
      }
    }
    add_inflow(cell, ffv, cell_rhs);
    if (pseudo_dt_ > 0) add_storage(cell, fv, m, node_h, node_h_old, cell_matrix, cell_rhs);
    cell->get_dof_indices(dofs);
    if (with_matrix)
      zero_constraints_.distribute_local_to_global(cell_matrix, cell_rhs, dofs, system_matrix_,
                                                   system_rhs_);
    else
      zero_constraints_.distribute_local_to_global(cell_rhs, dofs, system_rhs_);
  }
  if (with_matrix) system_matrix_.compress(VectorOperation::add);
  system_rhs_.compress(VectorOperation::add);
  return system_rhs_.l2_norm();
}

void Seepage::add_storage(const DoFHandler<2>::active_cell_iterator& cell,
                          const FEValues<2>& fv, const MaterialProperties& m,
                          Vector<double>& h, Vector<double>& h_old,
                          FullMatrix<double>& cell_matrix, Vector<double>& cell_rhs) const {
  // Lumped storage of a backward-Euler step: w_i [S(psi_i) - S(psi_i^old) + c_min (h_i -
  // h_i^old)] / dt with w_i the integral of the shape function i over the cell and psi_i the
  // nodal pressure head (Q1: the dofs are the vertices).
  constexpr double c_min = 1e-4;  // [1/m], a specific storage: keeps the saturated rows
  cell->get_dof_values(head_, h);
  cell->get_dof_values(head_old_, h_old);
  for (unsigned i = 0; i < h.size(); ++i) {
    double w = 0;
    for (unsigned q = 0; q < fv.n_quadrature_points; ++q) w += fv.shape_value(i, q) * fv.JxW(q);
    const double y = cell->vertex(i)[1], psi = h(i) - y, psi_old = h_old(i) - y;
    const materials::RetentionState r = m.retention.state(psi);
    cell_rhs(i) -= w * (r.saturation - m.retention.saturation(psi_old) +
                        c_min * (h(i) - h_old(i))) / pseudo_dt_;
    cell_matrix(i, i) += w * (r.capacity + c_min) / pseudo_dt_;
  }
}

void Seepage::add_inflow(const DoFHandler<2>::active_cell_iterator& cell, FEFaceValues<2>& ffv,
                         Vector<double>& cell_rhs) const {
  for (unsigned f = 0; f < cell->n_faces(); ++f) {
    if (!cell->face(f)->at_boundary()) continue;
    const auto b = boundaries_.find(cell->face(f)->boundary_id());
    if (b == boundaries_.end() || b->second.type != Type::flux) continue;
    ffv.reinit(cell, f);
    for (unsigned q = 0; q < ffv.n_quadrature_points; ++q)
      for (unsigned i = 0; i < cell_rhs.size(); ++i)
        cell_rhs(i) += b->second.value * ffv.shape_value(i, q) * ffv.JxW(q);
  }
}

void Seepage::assemble_system(bool with_constraints, const TrilinosWrappers::MPI::Vector& kr_head,
                              const TrilinosWrappers::MPI::Vector& reaction_head) {
  FEValues<2> fv(fe_, quadrature_,
                 update_values | update_gradients | update_quadrature_points | update_JxW_values);
  const QGauss<1> face_quadrature(2);
  FEFaceValues<2> ffv(fe_, face_quadrature, update_values | update_JxW_values);
  const unsigned n_dofs = fe_.n_dofs_per_cell(), n_q = quadrature_.size();
  FullMatrix<double> cell_matrix(n_dofs, n_dofs);
  Vector<double> cell_rhs(n_dofs), cell_head(n_dofs), cell_residual(n_dofs);
  std::vector<types::global_dof_index> dofs(n_dofs);
  std::vector<double> h(n_q);
  if (with_constraints) {
    system_matrix_ = 0;
    system_rhs_ = 0;
  } else {
    residual_ = 0;
  }
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    fv.get_function_values(kr_head, h);
    const MaterialProperties& m = material(cell->material_id());
    cell_matrix = 0;
    cell_rhs = 0;
    for (unsigned q = 0; q < n_q; ++q) {
      const double kr = m.retention.relative_conductivity(h[q] - fv.quadrature_point(q)[1]);
      const double kx = kr * m.k_h, ky = kr * m.k_v, w = fv.JxW(q);
      for (unsigned i = 0; i < n_dofs; ++i) {
        const Tensor<1, 2> gi = fv.shape_grad(i, q);
        for (unsigned j = 0; j < n_dofs; ++j) {
          const Tensor<1, 2> gj = fv.shape_grad(j, q);
          cell_matrix(i, j) += (kx * gi[0] * gj[0] + ky * gi[1] * gj[1]) * w;
        }
      }
    }
    add_inflow(cell, ffv, cell_rhs);
    cell->get_dof_indices(dofs);
    if (with_constraints) {
      constraints_.distribute_local_to_global(cell_matrix, cell_rhs, dofs, system_matrix_,
                                              system_rhs_);
    } else {
      // Nodal reactions r = A h - b of the unconstrained system: net inflow at each node.
      cell->get_dof_values(reaction_head, cell_head);
      cell_matrix.vmult(cell_residual, cell_head);
      cell_residual -= cell_rhs;
      residual_.add(dofs, cell_residual);
    }
  }
  if (with_constraints) {
    system_matrix_.compress(VectorOperation::add);
    system_rhs_.compress(VectorOperation::add);
  } else {
    residual_.compress(VectorOperation::add);
  }
}

void Seepage::solve() {
  TrilinosWrappers::MPI::Vector solution(owned_, comm_);
  solve_linear(solution, true);
  constraints_.distribute(solution);
  head_ = solution;
}

void Seepage::solve_linear(TrilinosWrappers::MPI::Vector& x, bool symmetric) {
  if (Utilities::MPI::max(core::interrupt_requested() ? 1 : 0, comm_) > 0)
    throw core::Interrupted("fem: interrupted in the seepage iterations");
  x.reinit(owned_, comm_);
  const SeepageSolver choice = settings_.seepage.solver;
  const bool direct =
      !symmetric && (choice == SeepageSolver::direct ||
                     (choice == SeepageSolver::automatic &&
                      dof_handler_.n_dofs() <= SeepageSettings::direct_max_dofs));
  if (direct) {
    SolverControl control(1, 0);
    TrilinosWrappers::SolverDirect lu(control);
    try {
      lu.solve(system_matrix_, x, system_rhs_);
    } catch (const std::exception& e) {
      throw core::NumericalError(std::string("seepage: the sparse LU solve failed: ") + e.what());
    }
    if (!std::isfinite(x.l2_norm()))
      throw core::NumericalError("seepage: the sparse LU solve gave a non-finite head change");
    summary_.cg_iterations = 1;
    return;
  }
  TrilinosWrappers::PreconditionAMG::AdditionalData data;
  data.elliptic = true;
  data.higher_order_elements = false;
  data.smoother_sweeps = 2;
  TrilinosWrappers::PreconditionAMG amg;
  amg.initialize(system_matrix_, data);
  const double rhs_norm = std::max(system_rhs_.l2_norm(), 1e-300);
  // A Newton correction needs no more than 1e-9 of its right-hand side: the nonlinear stop
  // (fem.seepage.tolerance) decides the accuracy of the head.
  const double relative = symmetric ? settings_.solver_tolerance
                                    : std::max(settings_.solver_tolerance, 1e-9);
  SolverControl control(std::max<unsigned>(1000, owned_.size()), relative * rhs_norm);
  try {
    if (symmetric) {
      SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
      cg.solve(system_matrix_, x, system_rhs_, amg);
    } else {
      SolverGMRES<TrilinosWrappers::MPI::Vector> gmres(
          control, SolverGMRES<TrilinosWrappers::MPI::Vector>::AdditionalData(100));
      gmres.solve(system_matrix_, x, system_rhs_, amg);
    }
  } catch (const SolverControl::NoConvergence& e) {
    std::ostringstream s;
    s << "seepage: " << (symmetric ? "CG" : "GMRES") << " did not converge in " << e.last_step
      << " iterations (residual " << e.last_residual << ")";
    throw core::NumericalError(s.str());
  }
  summary_.cg_iterations = control.last_step();
}

bool Seepage::update_seepage_faces(const TrilinosWrappers::MPI::Vector& kr_head) {
  if (face_nodes_.empty()) return false;
  assemble_system(false, kr_head, head_);
  TrilinosWrappers::MPI::Vector reaction(owned_, relevant_, comm_);
  reaction = residual_;
  int switched = 0;
  const double tiny = 1e-12 * head_range_;
  for (auto& [dof, node] : face_nodes_) {
    const double h = head_[dof], r = reaction[dof];
    if (node.second && r > 0) {
      node.second = false;  // water would enter through the face: no-flow there
      ++switched;
    } else if (!node.second && h > node.first + tiny) {
      node.second = true;  // positive pressure on the face: it seeps
      ++switched;
    }
  }
  return Utilities::MPI::max(switched, comm_) > 0;
}

void Seepage::compute_inflow() {
  assemble_system(false, head_, head_);
  TrilinosWrappers::MPI::Vector reaction(owned_, relevant_, comm_);
  reaction = residual_;
  std::map<unsigned, std::set<types::global_dof_index>> group_dofs;
  std::map<unsigned, double> flux_inflow;
  double wet_length = 0, exit_height = -1e300;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    for (const auto& face : cell->face_iterators()) {
      if (!face->at_boundary()) continue;
      const auto b = boundaries_.find(face->boundary_id());
      if (b == boundaries_.end()) continue;
      if (b->second.type == Type::flux) flux_inflow[b->first] += b->second.value * face->measure();
      if (b->second.type != Type::head && b->second.type != Type::seepage_face) continue;
      bool wet = true;
      for (unsigned v = 0; v < 2; ++v) {
        const auto dof = face->vertex_dof_index(v, 0);
        if (owned_.is_element(dof)) group_dofs[b->first].insert(dof);
        if (b->second.type == Type::seepage_face) {
          const bool w = face_nodes_.at(dof).second;
          wet = wet && w;
          if (w) exit_height = std::max(exit_height, face->vertex(v)[1]);
        }
      }
      if (b->second.type == Type::seepage_face && wet) wet_length += face->measure();
    }
  }
  // Each node's reaction is counted once: a node shared by a head boundary and a seepage face
  // (the foot of the face) with the head boundary, a node shared by two head boundaries or two
  // seepage faces (a corner, a toe between two faces) with the lower boundary id.
  std::set<types::global_dof_index> counted;
  for (const Type type : {Type::head, Type::seepage_face})
    for (auto& [id, dofs] : group_dofs) {
      if (boundaries_.at(id).type != type) continue;
      for (auto it = dofs.begin(); it != dofs.end();)
        it = counted.count(*it) ? dofs.erase(it) : std::next(it);
      counted.insert(dofs.begin(), dofs.end());
    }
  for (const auto& [id, name] : names_) {
    const auto b = boundaries_.find(id);
    if (b == boundaries_.end() || b->second.type == Type::no_flow) continue;
    double q = 0;
    if (b->second.type == Type::flux) {
      q = flux_inflow[id];
    } else {
      for (const auto dof : group_dofs[id]) q += reaction[dof];
    }
    summary_.inflow[name] = Utilities::MPI::sum(q, comm_);
  }
  summary_.seepage_face_length = Utilities::MPI::sum(wet_length, comm_);
  summary_.seepage_exit_height = Utilities::MPI::max(exit_height, comm_);
}

std::vector<double> Seepage::nodal_heads() const {
  std::vector<double> out;
  std::set<types::global_dof_index> done;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    for (unsigned v = 0; v < cell->n_vertices(); ++v) {
      const auto dof = cell->vertex_dof_index(v, 0);
      if (!owned_.is_element(dof) || !done.insert(dof).second) continue;
      out.insert(out.end(), {cell->vertex(v)[0], cell->vertex(v)[1], head_[dof]});
    }
  }
  return out;
}

std::vector<std::array<double, 2>> Seepage::phreatic_line() const {
  // psi = h - y is linear along an edge of a Q1 cell: one crossing at most.
  std::vector<double> local;
  std::set<unsigned> seen;
  const double tiny = 1e-12 * head_range_;
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    for (unsigned l = 0; l < cell->n_lines(); ++l) {
      const auto line = cell->line(l);
      if (!seen.insert(line->index()).second) continue;
      const double psi0 = head_[line->vertex_dof_index(0, 0)] - line->vertex(0)[1];
      const double psi1 = head_[line->vertex_dof_index(1, 0)] - line->vertex(1)[1];
      if (!((psi0 > tiny && psi1 < -tiny) || (psi0 < -tiny && psi1 > tiny))) continue;
      const double t = psi0 / (psi0 - psi1);
      const Point<2> p = line->vertex(0) + t * (line->vertex(1) - line->vertex(0));
      local.push_back(p[0]);
      local.push_back(p[1]);
    }
  }
  const auto all = Utilities::MPI::gather(comm_, local, 0);
  std::vector<std::array<double, 2>> points;
  for (const auto& part : all)
    for (std::size_t i = 0; i + 1 < part.size(); i += 2) points.push_back({part[i], part[i + 1]});
  std::sort(points.begin(), points.end());
  // An edge shared with a ghost cell of another rank is found twice.
  points.erase(std::unique(points.begin(), points.end(),
                           [](const auto& a, const auto& b) {
                             return std::abs(a[0] - b[0]) < 1e-12 && std::abs(a[1] - b[1]) < 1e-12;
                           }),
               points.end());
  return points;
}

template <typename F>
std::vector<double> Seepage::at_points(const Quadrature<2>& quadrature, F f) const {
  const unsigned n_q = quadrature.size();
  std::vector<double> out(tria_.n_active_cells() * n_q, 0.0);
  FEValues<2> fv(fe_, quadrature, update_values | update_quadrature_points);
  std::vector<double> h(n_q);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    fv.get_function_values(head_, h);
    const auto& retention = material(cell->material_id()).retention;
    for (unsigned q = 0; q < n_q; ++q)
      out[cell->active_cell_index() * n_q + q] = f(retention, h[q] - fv.quadrature_point(q)[1]);
  }
  return out;
}

std::vector<double> Seepage::pore_pressure(const Quadrature<2>& quadrature) const {
  const double gw = settings_.water_density * settings_.gravity;
  // Bishop: chi = S in the unsaturated zone (suction negative).
  return at_points(quadrature, [gw](const materials::Retention& r, double psi) {
    return r.saturation(psi) * gw * psi;
  });
}

std::vector<double> Seepage::saturation(const Quadrature<2>& quadrature) const {
  return at_points(quadrature,
                   [](const materials::Retention& r, double psi) { return r.saturation(psi); });
}

void Seepage::cell_fields(std::vector<double>& saturation, std::vector<double>& psi) const {
  const unsigned n_q = quadrature_.size();
  const auto s = this->saturation(quadrature_);
  const auto p = at_points(quadrature_, [](const materials::Retention&, double x) { return x; });
  saturation.assign(tria_.n_active_cells(), 0.0);
  psi.assign(tria_.n_active_cells(), 0.0);
  for (std::size_t c = 0; c < saturation.size(); ++c)
    for (unsigned q = 0; q < n_q; ++q) {
      saturation[c] += s[c * n_q + q] / n_q;
      psi[c] += p[c * n_q + q] / n_q;
    }
}

}  // namespace geohazard::fem_init
