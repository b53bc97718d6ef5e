#include "fem_init/geostatic.h"

#include <Epetra_MultiVector.h>
#include <Teuchos_ParameterList.hpp>

#include <deal.II/base/mpi.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/solver_cg.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/lac/trilinos_precondition.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "core/clock.h"
#include "core/error.h"
#include "core/log.h"
#include "fem_init/elastoplastic.h"
#include "fem_init/water_load.h"

namespace geohazard::fem_init {

using namespace dealii;

Geostatic::Geostatic(const parallel::distributed::Triangulation<2>& tria,
                     const FemSettings& settings, std::map<unsigned, MaterialProperties> materials,
                     std::map<unsigned, Support> supports)
    : tria_(tria),
      settings_(settings),
      materials_(std::move(materials)),
      supports_(std::move(supports)),
      comm_(tria.get_communicator()),
      fe_(FE_Q<2>(settings.degree), 2),
      dof_handler_(tria),
      quadrature_(settings.degree + 1) {
  if (settings_.method == GeostaticMethod::k0) find_layers();
}

void Geostatic::set_pore_pressure(std::vector<double> p) { pore_pressure_ = std::move(p); }

const MaterialProperties& Geostatic::material(unsigned id) const {
  const auto it = materials_.find(id);
  Assert(it != materials_.end(), ExcMessage("material id without properties"));
  return it->second;
}

using core::seconds_since;

void Geostatic::run() {
  auto t0 = std::chrono::steady_clock::now();
  setup_system();
  summary_.setup_seconds = seconds_since(t0);
  const std::size_t n_q = quadrature_.size() * tria_.n_active_cells();
  if (pore_pressure_.empty()) pore_pressure_.assign(n_q, 0.0);
  stress_.assign(n_q, {0, 0, 0, 0});
  if (settings_.method == GeostaticMethod::k0) {
    k0_procedure();
  } else if (settings_.any_plastic()) {
    plastic_loading();
  } else {
    t0 = std::chrono::steady_clock::now();
    assemble_system();
    summary_.assembly_seconds = seconds_since(t0);
    solve();
    t0 = std::chrono::steady_clock::now();
    compute_stresses();
    summary_.stress_seconds = seconds_since(t0);
  }
  summarise();
}

void Geostatic::setup_system() {
  dof_handler_.distribute_dofs(fe_);
  owned_ = dof_handler_.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler_, relevant_);
  displacement_.reinit(owned_, relevant_, comm_);
  system_rhs_.reinit(owned_, comm_);

  constraints_.clear();
  constraints_.reinit(relevant_);
  DoFTools::make_hanging_node_constraints(dof_handler_, constraints_);
  const FEValuesExtractors::Scalar ux(0), uy(1);
  for (const auto& [id, support] : supports_) {
    if (support == Support::free) continue;
    ComponentMask mask = support == Support::fixed      ? ComponentMask(2, true)
                         : support == Support::roller_x ? fe_.component_mask(ux)
                                                        : fe_.component_mask(uy);
    VectorTools::interpolate_boundary_values(dof_handler_, id, Functions::ZeroFunction<2>(2),
                                             constraints_, mask);
  }
  constraints_.close();

  DynamicSparsityPattern dsp(relevant_);
  DoFTools::make_sparsity_pattern(dof_handler_, dsp, constraints_, false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned_, comm_, relevant_);
  if (!settings_.any_plastic()) system_matrix_.reinit(owned_, owned_, dsp, comm_);
}

namespace {
/// sigma'_xx, yy, zz, xy and eps_p of the converged states.
void copy_states(const std::vector<materials::PlasticState>& states,
                 std::vector<std::array<double, 4>>& stress, std::vector<double>& eps_p) {
  stress.resize(states.size());
  eps_p.resize(states.size());
  for (std::size_t k = 0; k < states.size(); ++k) {
    const auto& s = states[k].stress;
    stress[k] = {s(0, 0), s(1, 1), s(2, 2), s(0, 1)};
    eps_p[k] = states[k].eps_p;
  }
}
}  // namespace

void Geostatic::plastic_loading() {
  ElastoPlasticLoading loading(dof_handler_, constraints_, quadrature_, materials_, settings_,
                               pore_pressure_);
  const LoadingResult r = loading.load(1.0);
  if (!r.converged)
    throw core::NumericalError(
        "geostatic: elasto-plastic gravity loading failed: " + r.failure +
        ". The ground does not carry its own weight with the strength given in fem.materials "
        "(a factor of safety below 1), or fem.plasticity allows too few iterations");
  copy_states(loading.states(), stress_, plastic_strain_);
  displacement_ = loading.displacement();
  summary_.plastic = true;
  summary_.max_displacement = r.max_displacement;
  summary_.load_increments = r.increments;
  summary_.newton_iterations = r.iterations;
  summary_.step_cuts = r.step_cuts;
  summary_.cycles = r.cycles;
  summary_.yielding_share = r.yielding_share;
}

FactorOfSafety Geostatic::factor_of_safety() {
  ElastoPlasticLoading loading(dof_handler_, constraints_, quadrature_, materials_, settings_,
                               pore_pressure_);
  std::vector<std::array<double, 4>> stress;
  double best = 0;
  auto trial = [&](double factor) {
    const LoadingResult r = loading.load(factor, settings_.factor_of_safety.min_stiffness_ratio);
    StrengthReductionTrial t;
    t.converged = r.converged;
    t.load_fraction = r.load_fraction;
    t.increments = r.increments;
    t.iterations = r.iterations;
    t.step_cuts = r.step_cuts;
    t.cycles = r.cycles;
    t.max_displacement = r.max_displacement;
    t.yielding_share = r.yielding_share;
    t.stiffness_ratio = r.stiffness_ratio;
    const bool stable = is_stable(t, settings_.factor_of_safety);
    std::ostringstream line;
    line << "strength reduction: F = " << factor << ' '
         << (stable         ? std::string("stable")
             : !r.converged ? "fails: " + r.failure
                            : "fails: the displacement jumps (stiffness ratio " +
                                  std::to_string(r.stiffness_ratio) + " < " +
                                  std::to_string(settings_.factor_of_safety.min_stiffness_ratio) +
                                  ")")
         << ", max |u| " << r.max_displacement << " m";
    core::Log::info(line.str());
    if (stable && factor > best) {
      best = factor;
      copy_states(loading.states(), stress, mechanism_strain_);
      mechanism_displacement_ = loading.displacement();
    }
    return t;
  };
  return find_factor_of_safety(settings_.factor_of_safety, trial);
}

void Geostatic::assemble_system() {
  FEValues<2> fv(fe_, quadrature_, update_values | update_gradients | update_JxW_values);
  const unsigned n_dofs = fe_.n_dofs_per_cell(), n_q = quadrature_.size();
  FullMatrix<double> cell_matrix(n_dofs, n_dofs);
  Vector<double> cell_rhs(n_dofs);
  std::vector<types::global_dof_index> dof_indices(n_dofs);
  std::vector<SymmetricTensor<2, 2>> eps(n_dofs);
  std::vector<double> div(n_dofs);
  std::vector<Tensor<1, 2>> phi(n_dofs);
  const FEValuesExtractors::Vector u(0);
  const double g = settings_.gravity;
  FEFaceValues<2> face_values(fe_, QGauss<1>(settings_.degree + 1),
                              update_values | update_normal_vectors | update_quadrature_points |
                                  update_JxW_values);

  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    cell_matrix = 0;
    cell_rhs = 0;
    const MaterialProperties& m = material(cell->material_id());
    const double G = m.E / (2 * (1 + m.nu));
    const double lambda = m.E * m.nu / ((1 + m.nu) * (1 - 2 * m.nu));
    const std::size_t base = cell->active_cell_index() * n_q;
    for (unsigned q = 0; q < n_q; ++q) {
      for (unsigned i = 0; i < n_dofs; ++i) {
        eps[i] = fv[u].symmetric_gradient(i, q);
        div[i] = fv[u].divergence(i, q);
        phi[i] = fv[u].value(i, q);
      }
      const double w = fv.JxW(q);
      const double p = pore_pressure_[base + q];
      for (unsigned i = 0; i < n_dofs; ++i) {
        for (unsigned j = 0; j <= i; ++j)
          cell_matrix(i, j) += (2 * G * (eps[i] * eps[j]) + lambda * div[i] * div[j]) * w;
        // Body force rho g in -y; the pore pressure enters as sigma = sigma' - p I.
        cell_rhs(i) += (-m.rho * g * phi[i][1] + p * div[i]) * w;
      }
    }
    for (unsigned i = 0; i < n_dofs; ++i)
      for (unsigned j = i + 1; j < n_dofs; ++j) cell_matrix(i, j) = cell_matrix(j, i);
    add_water_load(cell, face_values, settings_.water_load_ids, settings_.water_density * g, 1.0,
                   cell_rhs);
    cell->get_dof_indices(dof_indices);
    constraints_.distribute_local_to_global(cell_matrix, cell_rhs, dof_indices, system_matrix_,
                                            system_rhs_);
  }
  system_matrix_.compress(VectorOperation::add);
  system_rhs_.compress(VectorOperation::add);
}

void Geostatic::solve() {
  TrilinosWrappers::MPI::Vector solution(owned_, comm_);
  const double rhs_norm = system_rhs_.l2_norm();
  if (rhs_norm > 0) {
    auto t0 = std::chrono::steady_clock::now();
    TrilinosWrappers::PreconditionAMG::AdditionalData data;
    std::vector<std::vector<bool>> modes;
    DoFTools::extract_constant_modes(dof_handler_, ComponentMask(2, true), modes);
    data.constant_modes = modes;
    data.elliptic = true;
    data.higher_order_elements = settings_.degree > 1;
    data.smoother_sweeps = 2;
    data.aggregation_threshold = 0.02;
    // Near-null space of plane elasticity: the two translations and the in-plane rotation.
    // deal.II 9.4 passes only the (boolean) translations, so the three vectors go to ML's
    // parameter list directly; without the rotation the CG iterations grew with the mesh (74,
    // 106, 159 on the dumpsite at 5e4, 2e5, 8e5 DoFs).
    Teuchos::ParameterList ml;
    std::unique_ptr<Epetra_MultiVector> translations;
    data.set_parameters(ml, translations, system_matrix_);
    std::map<types::global_dof_index, Point<2>> points;
    DoFTools::map_dofs_to_support_points(MappingQ1<2>(), dof_handler_, points);
    const IndexSet x_dofs = DoFTools::extract_dofs(dof_handler_, ComponentMask(std::vector<bool>{true, false}));
    const unsigned n_local = owned_.n_elements();
    double sum[3] = {0, 0, 0};
    for (unsigned i = 0; i < n_local; ++i) {
      const Point<2>& p = points.at(owned_.nth_index_in_set(i));
      sum[0] += p[0];
      sum[1] += p[1];
      sum[2] += 1;
    }
    for (double& x : sum) x = Utilities::MPI::sum(x, comm_);
    const Point<2> centre(sum[0] / sum[2], sum[1] / sum[2]);
    std::vector<double> null_space(3 * n_local, 0.0);
    for (unsigned i = 0; i < n_local; ++i) {
      const auto dof = owned_.nth_index_in_set(i);
      const Tensor<1, 2> p = points.at(dof) - centre;
      const bool x = x_dofs.is_element(dof);
      null_space[i] = x ? 1 : 0;
      null_space[n_local + i] = x ? 0 : 1;
      null_space[2 * n_local + i] = x ? -p[1] : p[0];
    }
    ml.set("null space: type", "pre-computed");
    ml.set("null space: dimension", 3);
    ml.set("null space: vectors", null_space.data());
    // Energy-minimising prolongators (Sala & Tuminaro 2008) in place of the fixed damping of
    // smoothed aggregation: on the dumpsite (degree 2) the CG iterations grow as 47 / 65 / 81 / 97
    // from 2e4 to 1.3e6 DoFs, against 48 / 68 / 89 / 131; the set-up costs more (6.3 -> 9.8 s
    // on 2 ranks at 1.3e6 DoFs), CG much less (28.4 -> 18.8 s).
    ml.set("energy minimization: enable", true);
    TrilinosWrappers::PreconditionAMG amg;
    amg.initialize(system_matrix_, ml);
    summary_.amg_seconds = seconds_since(t0);
    t0 = std::chrono::steady_clock::now();
    SolverControl control(std::max<unsigned>(1000, 4 * owned_.size()),
                          settings_.solver_tolerance * rhs_norm);
    SolverCG<TrilinosWrappers::MPI::Vector> cg(control);
    try {
      cg.solve(system_matrix_, solution, system_rhs_, amg);
    } catch (const SolverControl::NoConvergence& e) {
      std::ostringstream s;
      s << "geostatic: CG did not converge in " << e.last_step << " iterations (residual "
        << e.last_residual << ", target " << control.tolerance()
        << "): check that the supports hold the body (fem.boundaries)";
      throw core::NumericalError(s.str());
    }
    summary_.cg_iterations = control.last_step();
    summary_.cg_seconds = seconds_since(t0);
  }
  constraints_.distribute(solution);
  summary_.max_displacement = solution.linfty_norm();
  displacement_ = solution;
}

void Geostatic::compute_stresses() {
  FEValues<2> fv(fe_, quadrature_, update_gradients);
  const unsigned n_q = quadrature_.size();
  std::vector<SymmetricTensor<2, 2>> strain(n_q);
  const FEValuesExtractors::Vector u(0);
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    fv[u].get_function_symmetric_gradients(displacement_, strain);
    const MaterialProperties& m = material(cell->material_id());
    const double G = m.E / (2 * (1 + m.nu));
    const double lambda = m.E * m.nu / ((1 + m.nu) * (1 - 2 * m.nu));
    const std::size_t base = cell->active_cell_index() * n_q;
    for (unsigned q = 0; q < n_q; ++q) {
      const double tr = trace(strain[q]);
      // Plane strain: eps_zz = 0, so sigma'_zz = lambda tr(eps).
      stress_[base + q] = {lambda * tr + 2 * G * strain[q][0][0],
                           lambda * tr + 2 * G * strain[q][1][1], lambda * tr,
                           2 * G * strain[q][0][1]};
    }
  }
}

void Geostatic::find_layers() {
  // Level ground: each material fills a horizontal band [bottom, top]; the bands must not
  // overlap and the ground surface must be flat.
  const unsigned max_id = materials_.empty() ? 0 : materials_.rbegin()->first;
  std::vector<double>& bottom = band_bottom_;
  std::vector<double>& top = band_top_;
  bottom.assign(max_id + 1, 1e300);
  top.assign(max_id + 1, -1e300);
  for (const auto& cell : tria_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    for (unsigned v = 0; v < cell->n_vertices(); ++v) {
      const double y = cell->vertex(v)[1];
      bottom[cell->material_id()] = std::min(bottom[cell->material_id()], y);
      top[cell->material_id()] = std::max(top[cell->material_id()], y);
    }
  }
  MPI_Allreduce(MPI_IN_PLACE, bottom.data(), static_cast<int>(bottom.size()), MPI_DOUBLE, MPI_MIN,
                comm_);
  MPI_Allreduce(MPI_IN_PLACE, top.data(), static_cast<int>(top.size()), MPI_DOUBLE, MPI_MAX,
                comm_);
  std::vector<unsigned>& bands = bands_;
  bands.clear();
  for (const auto& [id, m] : materials_)
    if (top[id] > bottom[id]) bands.push_back(id);
  std::sort(bands.begin(), bands.end(), [&](unsigned a, unsigned b) { return top[a] > top[b]; });
  const double surface = bands.empty() ? 0 : top[bands.front()];
  const double height = bands.empty() ? 1 : surface - bottom[bands.back()];
  const double tol = 1e-9 * height;
  for (std::size_t b = 1; b < bands.size(); ++b)
    if (bottom[bands[b - 1]] < top[bands[b]] - tol)
      throw core::InputError(settings_.scene_file, "fem.geostatic.method",
                             "the K0 procedure needs level ground, but materials '" +
                                 material(bands[b - 1]).name + "' and '" +
                                 material(bands[b]).name +
                                 "' are not horizontal layers; use gravity loading");
  bool flat = true;
  const FE_Q<2> linear(1);  // FEFaceValues keeps a pointer to it
  FEFaceValues<2> ffv(linear, QGauss<1>(1), update_normal_vectors | update_quadrature_points);
  for (const auto& cell : tria_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    for (unsigned f = 0; f < cell->n_faces(); ++f) {
      if (!cell->face(f)->at_boundary()) continue;
      ffv.reinit(cell, f);
      if (ffv.normal_vector(0)[1] > 1e-6 && std::abs(ffv.quadrature_point(0)[1] - surface) > tol)
        flat = false;
    }
  }
  if (Utilities::MPI::min(flat ? 1 : 0, comm_) == 0)
    throw core::InputError(settings_.scene_file, "fem.geostatic.method",
                           "the K0 procedure needs level ground, but the ground surface is not "
                           "flat; use gravity loading");
}

void Geostatic::k0_procedure() {
  const std::vector<unsigned>& bands = bands_;
  const std::vector<double>& bottom = band_bottom_;
  const std::vector<double>& top = band_top_;
  FEValues<2> fv(fe_, quadrature_, update_quadrature_points);
  const unsigned n_q = quadrature_.size();
  const double g = settings_.gravity;
  // Free water on the level ground surface (fem.water_loads on a curve of it) adds its weight.
  double water_above = 0;
  if (!settings_.water_load_ids.empty() && !bands.empty()) {
    const double surface = top[bands.front()];
    const FE_Q<2> linear(1);
    FEFaceValues<2> ffv(linear, QGauss<1>(1), update_normal_vectors | update_quadrature_points);
    double level = -1e300;
    for (const auto& cell : tria_.active_cell_iterators()) {
      if (!cell->is_locally_owned()) continue;
      for (unsigned f = 0; f < cell->n_faces(); ++f) {
        if (!cell->face(f)->at_boundary()) continue;
        const auto it = settings_.water_load_ids.find(cell->face(f)->boundary_id());
        if (it == settings_.water_load_ids.end()) continue;
        ffv.reinit(cell, f);
        if (ffv.normal_vector(0)[1] > 1e-6) level = std::max(level, it->second);
      }
    }
    level = Utilities::MPI::max(level, comm_);
    water_above = settings_.water_density * g * std::max(0.0, level - surface);
  }
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    const double K0 = material(cell->material_id()).k0_value();
    const std::size_t base = cell->active_cell_index() * n_q;
    for (unsigned q = 0; q < n_q; ++q) {
      const double y = fv.quadrature_point(q)[1];
      // Total vertical stress: the weight of the bands above y [Pa], compression negative.
      double overburden = water_above;
      for (unsigned id : bands)
        overburden += material(id).rho * g * std::max(0.0, top[id] - std::max(y, bottom[id]));
      const double sv = -overburden + pore_pressure_[base + q];
      stress_[base + q] = {K0 * sv, sv, K0 * sv, 0.0};
    }
  }
}

void Geostatic::summarise() {
  FEValues<2> fv(fe_, quadrature_, update_values | update_JxW_values);
  const unsigned n_q = quadrature_.size();
  std::vector<Tensor<1, 2>> u(n_q);
  const FEValuesExtractors::Vector disp(0);
  GeostaticSummary& s = summary_;
  double local[7] = {0, 0, 0, 0, 0, 0, 0};
  for (const auto& cell : dof_handler_.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fv.reinit(cell);
    fv[disp].get_function_values(displacement_, u);
    const std::size_t base = cell->active_cell_index() * n_q;
    for (unsigned q = 0; q < n_q; ++q) {
      const double w = fv.JxW(q);
      local[0] += w;
      local[1] += u[q] * u[q] * w;
      for (int c = 0; c < 4; ++c) local[2 + c] += stress_[base + q][c] * w;
      local[6] += pore_pressure_[base + q] * w;
    }
  }
  double global[7];
  Utilities::MPI::sum(ArrayView<const double>(local, 7), comm_, ArrayView<double>(global, 7));
  s.area = global[0];
  s.displacement_l2 = std::sqrt(global[1]);
  for (int c = 0; c < 4; ++c) s.stress_integral[c] = global[2 + c];
  s.pore_pressure_integral = global[6];
  s.n_cells = tria_.n_global_active_cells();
  s.n_dofs = dof_handler_.n_dofs();
}

}  // namespace geohazard::fem_init
