#include "fem_init/elastoplastic.h"

#include <deal.II/base/mpi.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_solver.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/log.h"
#include "core/progress.h"
#include "fem_init/water_load.h"

namespace geohazard::fem_init {

using namespace dealii;

bool ElastoPlasticLoading::PointLaw::update(materials::PlasticState& state,
                                            const materials::Tensor2& d_eps,
                                            materials::Tangent* tangent) const {
  const materials::Tensor2 no_spin = materials::Tensor2::Zero();
  if (mohr_coulomb)
    return mohr_coulomb->update(state, d_eps, no_spin, tangent) != materials::Regime::elastic;
  if (drucker_prager)
    return drucker_prager->update(state, d_eps, no_spin, tangent) != materials::Regime::elastic;
  state.stress += elasticity.stress_increment(d_eps);
  if (tangent) *tangent = elasticity.tangent();
  return false;
}

ElastoPlasticLoading::ElastoPlasticLoading(const DoFHandler<2>& dof,
                                           const AffineConstraints<double>& constraints,
                                           const Quadrature<2>& quadrature,
                                           const std::map<unsigned, MaterialProperties>& materials,
                                           const FemSettings& settings,
                                           const std::vector<double>& pore_pressure)
    : dof_(dof),
      constraints_(constraints),
      quadrature_(quadrature),
      materials_(materials),
      settings_(settings),
      pore_pressure_(pore_pressure),
      comm_(dof.get_triangulation().get_communicator()) {
  owned_ = dof_.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_, relevant_);
  DynamicSparsityPattern dsp(relevant_);
  DoFTools::make_sparsity_pattern(dof_, dsp, constraints_, false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned_, comm_, relevant_);
  matrix_.reinit(owned_, owned_, dsp, comm_);
  residual_.reinit(owned_, comm_);
  delta_.reinit(owned_, comm_);
  du_owned_.reinit(owned_, comm_);
  u_owned_.reinit(owned_, comm_);
  last_du_.reinit(owned_, comm_);
  u_.reinit(owned_, relevant_, comm_);
  du_.reinit(owned_, relevant_, comm_);
}

ElastoPlasticLoading::~ElastoPlasticLoading() = default;

void ElastoPlasticLoading::build_laws(double strength_factor) {
  laws_.clear();
  for (const auto& [id, m] : materials_) {
    PointLaw law;
    law.elasticity = {m.E, m.nu};
    const materials::Strength strength = m.strength.reduced(strength_factor);
    if (m.model == ConstitutiveModel::mohr_coulomb)
      law.mohr_coulomb.emplace(law.elasticity, strength);
    else if (m.model == ConstitutiveModel::drucker_prager)
      law.drucker_prager.emplace(law.elasticity, strength, settings_.plasticity.dp_match);
    laws_.emplace(id, std::move(law));
  }
  const unsigned n_q = quadrature_.size();
  const std::size_t n = dof_.get_triangulation().n_active_cells() * n_q;
  points_.clear();
  point_law_.assign(n, nullptr);
  for (const auto& cell : dof_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    const std::size_t base = cell->active_cell_index() * n_q;
    for (unsigned q = 0; q < n_q; ++q) {
      points_.push_back(base + q);
      point_law_[base + q] = &laws_.at(cell->material_id());
    }
  }
  strain_.assign(n, Eigen::Vector3d::Zero());
  tangent_.assign(n, Eigen::Matrix3d::Zero());
}

void ElastoPlasticLoading::update_points(bool with_matrix) {
  // The constitutive updates are independent per point and the bulk of the work: a parallel
  // loop whose results do not depend on the number of threads.
  const long n = static_cast<long>(points_.size());
  const int plane[3] = {0, 1, 3};  // Voigt rows/columns of xx, yy, xy
#pragma omp parallel for schedule(static)
  for (long i = 0; i < n; ++i) {
    const std::size_t k = points_[i];
    const Eigen::Vector3d& e = strain_[k];
    materials::Tensor2 d_eps = materials::Tensor2::Zero();
    d_eps(0, 0) = e[0];
    d_eps(1, 1) = e[1];
    d_eps(0, 1) = d_eps(1, 0) = e[2];
    materials::PlasticState state = states_[k];
    materials::Tangent tangent;
    yielding_[k] = point_law_[k]->update(state, d_eps, with_matrix ? &tangent : nullptr);
    trial_[k] = state;
    if (with_matrix)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b) tangent_[k](a, b) = tangent(plane[a], plane[b]);
  }
}

double ElastoPlasticLoading::assemble(double load, bool with_matrix) {
  const FiniteElement<2>& fe = dof_.get_fe();
  FEValues<2> fv(fe, quadrature_, update_values | update_gradients | update_JxW_values);
  const unsigned n_dofs = fe.n_dofs_per_cell(), n_q = quadrature_.size();
  const FEValuesExtractors::Vector u(0);
  std::vector<SymmetricTensor<2, 2>> strain(n_q);
  for (const auto& cell : dof_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    fv[u].get_function_symmetric_gradients(du_, strain);
    const std::size_t base = cell->active_cell_index() * n_q;
    for (unsigned q = 0; q < n_q; ++q)
      strain_[base + q] = {strain[q][0][0], strain[q][1][1], strain[q][0][1]};
  }
  update_points(with_matrix);

  FullMatrix<double> cell_matrix(n_dofs, n_dofs);
  Vector<double> cell_rhs(n_dofs);
  std::vector<types::global_dof_index> dof_indices(n_dofs);
  // Per shape function: engineering strain (xx, yy, 2 xy) and C e_j.
  std::vector<Eigen::Vector3d> e(n_dofs), ce(n_dofs);
  const double g = settings_.gravity;
  FEFaceValues<2> face_values(fe, QGauss<1>(fe.degree + 1),
                              update_values | update_normal_vectors | update_quadrature_points |
                                  update_JxW_values);
  if (with_matrix) matrix_ = 0;
  residual_ = 0;
  for (const auto& cell : dof_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    cell_matrix = 0;
    cell_rhs = 0;
    const double rho = materials_.at(cell->material_id()).rho;
    const std::size_t base = cell->active_cell_index() * n_q;
    for (unsigned q = 0; q < n_q; ++q) {
      const materials::Tensor2& s = trial_[base + q].stress;
      const Eigen::Vector3d sigma(s(0, 0), s(1, 1), s(0, 1));
      const double w = fv.JxW(q), p = pore_pressure_[base + q];
      for (unsigned i = 0; i < n_dofs; ++i) {
        const SymmetricTensor<2, 2> eps = fv[u].symmetric_gradient(i, q);
        e[i] = {eps[0][0], eps[1][1], 2 * eps[0][1]};
        const double div = eps[0][0] + eps[1][1], phi_y = fv[u].value(i, q)[1];
        // Weight and pore pressure rise with the load factor: sigma = sigma' - p I.
        cell_rhs(i) += (load * (-rho * g * phi_y + p * div) - sigma.dot(e[i])) * w;
      }
      if (!with_matrix) continue;
      const Eigen::Matrix3d& C = tangent_[base + q];
      for (unsigned j = 0; j < n_dofs; ++j) ce[j] = C * e[j];
      for (unsigned i = 0; i < n_dofs; ++i)
        for (unsigned j = 0; j < n_dofs; ++j) cell_matrix(i, j) += e[i].dot(ce[j]) * w;
    }
    // The water on the ground rises with the load factor, like the weight.
    add_water_load(cell, face_values, settings_.water_load_ids, settings_.water_density * g, load,
                   cell_rhs);
    cell->get_dof_indices(dof_indices);
    if (with_matrix)
      constraints_.distribute_local_to_global(cell_matrix, cell_rhs, dof_indices, matrix_,
                                              residual_);
    else
      constraints_.distribute_local_to_global(cell_rhs, dof_indices, residual_);
  }
  if (with_matrix) matrix_.compress(VectorOperation::add);
  residual_.compress(VectorOperation::add);
  return residual_.l2_norm();
}

bool ElastoPlasticLoading::solve_increment(double load, double predictor, LoadingResult& result) {
  // Start from the last converged increment scaled to this one (zero for the first): the
  // points that yielded then yield again, so the first tangent is already elasto-plastic.
  double r_zero = 0;
  if (predictor != 0) {
    du_owned_ = 0;
    du_ = du_owned_;
    r_zero = assemble(load, false);
  }
  du_owned_ = last_du_;
  du_owned_ *= predictor;
  du_ = du_owned_;
  double r = assemble(load, true);
  if (predictor != 0 && !(r < r_zero)) {
    du_owned_ = 0;
    du_ = du_owned_;
    r = assemble(load, true);
  }
  const double target = settings_.plasticity.tolerance * load * load_norm_;
  ResidualHistory history;  // an exact cycle ends the increment at once
  for (int it = 0; it < settings_.plasticity.max_iterations; ++it) {
    if (Utilities::MPI::max(core::interrupt_requested() ? 1 : 0, comm_) > 0)
      throw core::Interrupted("fem: interrupted in the elasto-plastic loading at load fraction " +
                              std::to_string(load));
    if (!std::isfinite(r)) return false;
    if (r <= target) return true;
    delta_ = 0;
    SolverControl control(1, 0);
    TrilinosWrappers::SolverDirect direct(control);
    try {
      direct.solve(matrix_, delta_, residual_);
    } catch (const std::exception&) {
      return false;  // a singular tangent: the body has become a mechanism
    }
    constraints_.distribute(delta_);
    // Backtracking: halve the step while the residual grows (at most three times). The steps
    // tried need the residual only; the tangent is assembled once, at the step taken.
    const TrilinosWrappers::MPI::Vector start = du_owned_;
    double step = 1;
    for (int ls = 0;; ++ls) {
      du_owned_ = start;
      du_owned_.add(step, delta_);
      du_ = du_owned_;
      const double r_new = assemble(load, false);
      ++result.iterations;
      if (r_new < r || ls == 3) {
        r = r_new;
        break;
      }
      step *= 0.5;
    }
    if (core::Log::level() == core::Log::Level::verbose) {
      std::ostringstream m;
      m << "  load " << load << " iteration " << it << ": residual / load " << r / (load * load_norm_)
        << " (line search step " << step << ")";
      core::Log::detail(m.str());
    }
    if (r > target && history.repeats(r)) {
      ++result.cycles;
      return false;
    }
    if (std::isfinite(r) && r > target) assemble(load, true);
  }
  return std::isfinite(r) && r <= target;
}

LoadingResult ElastoPlasticLoading::load(double strength_factor, double min_stiffness_ratio) {
  build_laws(strength_factor);
  const std::size_t n = dof_.get_triangulation().n_active_cells() * quadrature_.size();
  states_.assign(n, materials::PlasticState{});
  trial_ = states_;
  yielding_.assign(n, 0);
  yielded_ = yielding_;
  u_owned_ = 0;
  u_ = u_owned_;
  du_owned_ = 0;
  du_ = du_owned_;
  load_norm_ = assemble(1.0, false);  // stress free: the residual is the external load

  LoadingResult result;
  const PlasticitySettings& ps = settings_.plasticity;
  const double initial = 1.0 / ps.load_steps;
  const double smallest = initial / std::pow(2.0, ps.max_step_cuts);
  double lambda = 0, d_lambda = initial, last_d_lambda = 0;
  double first_compliance = 0;  // |du_1| / dlambda_1 [m]
  last_du_ = 0;
  while (load_norm_ > 0 && lambda < 1.0 - 1e-12) {
    const double next = std::min(1.0, lambda + d_lambda);
    const double predictor = last_d_lambda > 0 ? (next - lambda) / last_d_lambda : 0.0;
    if (solve_increment(next, predictor, result)) {
      states_ = trial_;
      yielded_ = yielding_;
      u_owned_ += du_owned_;
      last_du_ = du_owned_;
      last_d_lambda = next - lambda;
      lambda = next;
      ++result.increments;
      const double compliance = du_owned_.l2_norm() / last_d_lambda;
      if (result.increments == 1) first_compliance = compliance;
      result.stiffness_ratio = compliance > 0 ? first_compliance / compliance : 1.0;
      if (result.stiffness_ratio < min_stiffness_ratio) {
        std::ostringstream s;
        s << "the displacement jumps at load fraction " << lambda << " (stiffness ratio "
          << result.stiffness_ratio << " < " << min_stiffness_ratio << ")";
        result.failure = s.str();
        break;
      }
      d_lambda = std::min(initial, 2 * d_lambda);
      continue;
    }
    if (d_lambda <= smallest * (1 + 1e-9)) {
      std::ostringstream s;
      s << "Newton iterations did not converge from load fraction " << lambda
        << " even with the smallest increment " << d_lambda << " (fem.plasticity.load_steps "
        << ps.load_steps << " halved " << ps.max_step_cuts << " times)";
      result.failure = s.str();
      break;
    }
    d_lambda *= 0.5;
    ++result.step_cuts;
  }
  result.converged = lambda >= 1.0 - 1e-12;
  result.load_fraction = load_norm_ > 0 ? lambda : 1.0;
  u_ = u_owned_;
  result.max_displacement = u_owned_.linfty_norm();
  double counts[2] = {0, 0};
  for (const auto& cell : dof_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    const std::size_t base = cell->active_cell_index() * quadrature_.size();
    for (unsigned q = 0; q < quadrature_.size(); ++q) {
      counts[0] += 1;
      counts[1] += yielded_[base + q] ? 1 : 0;
    }
  }
  double total[2];
  Utilities::MPI::sum(ArrayView<const double>(counts, 2), comm_, ArrayView<double>(total, 2));
  result.yielding_share = total[0] > 0 ? total[1] / total[0] : 0;
  return result;
}

}  // namespace geohazard::fem_init
