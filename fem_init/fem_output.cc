#include "fem_init/fem_output.h"

#include <deal.II/base/mpi.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/fe/mapping_q1.h>
#include <deal.II/numerics/data_out.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numeric>

#include "core/files.h"
#include "core/hdf5_file.h"

namespace geohazard::fem_init {

using namespace dealii;

void write_fields(const std::string& directory, const Geostatic& geostatic,
                  const Seepage* seepage, const Seepage* trigger,
                  const std::vector<double>* trigger_pore_pressure) {
  const auto& dof = geostatic.dof_handler();
  const auto& tria = dof.get_triangulation();
  const unsigned n_q = geostatic.quadrature().size();
  const auto& sigma = geostatic.effective_stress();
  const auto& p = geostatic.pore_pressure();

  const std::size_t n = tria.n_active_cells();
  Vector<float> s[4] = {Vector<float>(n), Vector<float>(n), Vector<float>(n), Vector<float>(n)};
  Vector<float> pressure(n), mean(n), deviatoric(n), material(n), rank(n);
  for (const auto& cell : tria.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    const std::size_t c = cell->active_cell_index();
    double avg[4] = {0, 0, 0, 0}, pa = 0;
    for (unsigned q = 0; q < n_q; ++q) {
      for (int k = 0; k < 4; ++k) avg[k] += sigma[c * n_q + q][k] / n_q;
      pa += p[c * n_q + q] / n_q;
    }
    for (int k = 0; k < 4; ++k) s[k][c] = static_cast<float>(avg[k]);
    pressure[c] = static_cast<float>(pa);
    const double pm = -(avg[0] + avg[1] + avg[2]) / 3.0;  // positive in compression
    const double dx = avg[0] + pm, dy = avg[1] + pm, dz = avg[2] + pm;
    const double j2 = 0.5 * (dx * dx + dy * dy + dz * dz) + avg[3] * avg[3];
    mean[c] = static_cast<float>(pm);
    deviatoric[c] = static_cast<float>(std::sqrt(3.0 * j2));
    material[c] = static_cast<float>(cell->material_id());
    rank[c] = static_cast<float>(cell->subdomain_id());
  }

  DataOut<2> out;
  out.attach_dof_handler(dof);
  const std::vector<std::string> names(2, "displacement [m]");
  const std::vector<DataComponentInterpretation::DataComponentInterpretation> vector(
      2, DataComponentInterpretation::component_is_part_of_vector);
  out.add_data_vector(geostatic.displacement(), names, DataOut<2>::type_dof_data, vector);
  out.add_data_vector(s[0], "stress_eff_xx [Pa]", DataOut<2>::type_cell_data);
  out.add_data_vector(s[1], "stress_eff_yy [Pa]", DataOut<2>::type_cell_data);
  out.add_data_vector(s[2], "stress_eff_zz [Pa]", DataOut<2>::type_cell_data);
  out.add_data_vector(s[3], "stress_eff_xy [Pa]", DataOut<2>::type_cell_data);
  out.add_data_vector(mean, "mean_effective_stress [Pa]", DataOut<2>::type_cell_data);
  out.add_data_vector(deviatoric, "deviatoric_stress_q [Pa]", DataOut<2>::type_cell_data);
  out.add_data_vector(pressure, "pore_pressure [Pa]", DataOut<2>::type_cell_data);
  out.add_data_vector(material, "material_id", DataOut<2>::type_cell_data);
  out.add_data_vector(rank, "mpi_rank", DataOut<2>::type_cell_data);
  // Cell averages of a quadrature-point field (eps_p of the geostatic state, of the mechanism).
  auto cell_average = [&](const std::vector<double>& field) {
    Vector<float> avg(n);
    for (const auto& cell : tria.active_cell_iterators()) {
      if (!cell->is_locally_owned()) continue;
      const std::size_t c = cell->active_cell_index();
      double a = 0;
      for (unsigned q = 0; q < n_q; ++q) a += field[c * n_q + q] / n_q;
      avg[c] = static_cast<float>(a);
    }
    return avg;
  };
  Vector<float> eps_p, mechanism_eps_p;
  if (!geostatic.plastic_strain().empty()) {
    eps_p = cell_average(geostatic.plastic_strain());
    out.add_data_vector(eps_p, "plastic_strain [-]", DataOut<2>::type_cell_data);
  }
  if (!geostatic.mechanism_plastic_strain().empty()) {
    mechanism_eps_p = cell_average(geostatic.mechanism_plastic_strain());
    out.add_data_vector(mechanism_eps_p, "fos_plastic_strain [-]", DataOut<2>::type_cell_data);
    const std::vector<std::string> fos_names(2, "fos_displacement [m]");
    out.add_data_vector(geostatic.mechanism_displacement(), fos_names,
                        DataOut<2>::type_dof_data, vector);
  }
  std::vector<double> saturation, psi;
  Vector<float> saturation_out, psi_out;
  if (seepage) {
    seepage->cell_fields(saturation, psi);
    saturation_out.reinit(n);
    psi_out.reinit(n);
    for (std::size_t c = 0; c < n; ++c) {
      saturation_out[c] = static_cast<float>(saturation[c]);
      psi_out[c] = static_cast<float>(psi[c]);
    }
    out.add_data_vector(seepage->dof_handler(), seepage->head(), "total_head [m]");
    out.add_data_vector(saturation_out, "saturation [-]", DataOut<2>::type_cell_data);
    out.add_data_vector(psi_out, "pressure_head [m]", DataOut<2>::type_cell_data);
  }
  Vector<float> trigger_pressure;
  if (trigger && trigger_pore_pressure) {
    trigger_pressure = cell_average(*trigger_pore_pressure);
    out.add_data_vector(trigger->dof_handler(), trigger->head(), "trigger_total_head [m]");
    out.add_data_vector(trigger_pressure, "trigger_pore_pressure [Pa]",
                        DataOut<2>::type_cell_data);
  }
  out.build_patches(geostatic.dof_handler().get_fe().degree);

  const MPI_Comm comm = tria.get_communicator();
  const std::string pvtu =
      out.write_vtu_with_pvtu_record(directory + "/", "fem", 0, comm, 4);
  if (Utilities::MPI::this_mpi_process(comm) == 0) {
    std::ofstream pvd(core::temporary_name(directory + "/fem.pvd"));
    DataOutBase::write_pvd_record(pvd, {{0.0, pvtu}});
    pvd.close();
    core::commit_file(core::temporary_name(directory + "/fem.pvd"), directory + "/fem.pvd");
  }
}

void write_state(const std::string& directory, const Geostatic& geostatic, const Seepage* seepage,
                 const std::map<unsigned, std::string>& material_names,
                 const FemSettings& settings, const FactorOfSafety* factor_of_safety,
                 const std::vector<double>* trigger_pore_pressure) {
  const auto& dof = geostatic.dof_handler();
  const auto& tria = dof.get_triangulation();
  const Quadrature<2>& quadrature = geostatic.quadrature();
  const unsigned n_q = quadrature.size();
  const auto& sigma = geostatic.effective_stress();
  const auto& p = geostatic.pore_pressure();
  const auto& eps_p = geostatic.plastic_strain();
  const bool plastic = !eps_p.empty();
  const std::vector<double> saturation =
      seepage ? seepage->saturation(quadrature) : std::vector<double>{};
  const MappingQ1<2> mapping;  // FEValues keeps pointers to the mapping and element
  const FE_Q<2> linear(1);
  FEValues<2> fv(mapping, linear, quadrature, update_quadrature_points | update_JxW_values);
  constexpr unsigned ccw[4] = {0, 1, 3, 2};  // deal.II's lexicographic corners, anticlockwise
  // One block per locally owned cell: its CellId (4 numbers), material, corners, corner
  // displacement and head, then per point x, y, w, sigma' (4), p, S, eps_p, trigger p.
  const std::size_t per_point = 11, block = 4 + 1 + 8 + 8 + 4 + n_q * per_point;
  std::vector<double> local;
  for (const auto& cell : dof.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    const auto id = cell->id().to_binary<2>();
    local.insert(local.end(), id.begin(), id.end());
    local.push_back(cell->material_id());
    for (const unsigned v : ccw) local.insert(local.end(), {cell->vertex(v)[0], cell->vertex(v)[1]});
    for (const unsigned v : ccw)
      for (unsigned c = 0; c < 2; ++c)
        local.push_back(geostatic.displacement()[cell->vertex_dof_index(v, c)]);
    if (seepage) {
      const typename DoFHandler<2>::active_cell_iterator sc(&tria, cell->level(), cell->index(),
                                                             &seepage->dof_handler());
      for (const unsigned v : ccw) local.push_back(seepage->head()[sc->vertex_dof_index(v, 0)]);
    } else {
      local.insert(local.end(), 4, 0.0);
    }
    fv.reinit(typename Triangulation<2>::active_cell_iterator(cell));
    const std::size_t base = cell->active_cell_index() * n_q;
    for (unsigned q = 0; q < n_q; ++q) {
      local.insert(local.end(), {fv.quadrature_point(q)[0], fv.quadrature_point(q)[1], fv.JxW(q)});
      for (int k = 0; k < 4; ++k) local.push_back(sigma[base + q][k]);
      local.push_back(p[base + q]);
      local.push_back(seepage ? saturation[base + q] : 1.0);
      local.push_back(plastic ? eps_p[base + q] : 0.0);
      local.push_back(trigger_pore_pressure ? (*trigger_pore_pressure)[base + q] : 0.0);
    }
  }
  const auto comm = tria.get_communicator();
  const auto parts = Utilities::MPI::gather(comm, local, 0);
  if (Utilities::MPI::this_mpi_process(comm) != 0) return;
  std::vector<double> all;
  for (const auto& part : parts) all.insert(all.end(), part.begin(), part.end());
  const std::size_t n = all.size() / block;
  std::vector<std::size_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return std::lexicographical_compare(&all[a * block], &all[a * block] + 4, &all[b * block],
                                        &all[b * block] + 4);
  });
  std::vector<std::int32_t> material;
  std::vector<double> vertices, displacement, head, xy, weight, stress, pressure, sat, strain,
      trigger;
  for (const std::size_t c : order) {
    const double* b = &all[c * block];
    material.push_back(static_cast<std::int32_t>(b[4]));
    vertices.insert(vertices.end(), b + 5, b + 13);
    displacement.insert(displacement.end(), b + 13, b + 21);
    head.insert(head.end(), b + 21, b + 25);
    for (unsigned q = 0; q < n_q; ++q) {
      const double* x = b + 25 + q * per_point;
      xy.insert(xy.end(), {x[0], x[1]});
      weight.push_back(x[2]);
      stress.insert(stress.end(), x + 3, x + 7);
      pressure.push_back(x[7]);
      sat.push_back(x[8]);
      strain.push_back(x[9]);
      trigger.push_back(x[10]);
    }
  }
  core::Hdf5Writer out(directory + "/fem_state.h5");
  out.attribute("format", std::string("geohazard-fem-state-1"));
  out.attribute("cells", static_cast<std::int64_t>(n));
  out.attribute("points per cell", static_cast<std::int64_t>(n_q));
  out.attribute("gravity", settings.gravity);
  out.attribute("water density", settings.water_density);
  std::string names;
  for (const auto& [id, name] : material_names)
    names += (names.empty() ? "" : ";") + std::to_string(id) + ":" + name;
  out.attribute("material names", names);
  if (!settings.state_keys.empty()) out.attribute("scene keys", settings.state_keys);
  out.write("cells/material_id", material);
  out.write("cells/vertices", vertices);
  out.write("cells/displacement", displacement);
  if (seepage) out.write("cells/head", head);
  out.write("quadrature/xy", xy);
  out.write("quadrature/weight", weight);
  out.write("quadrature/stress_eff", stress);
  out.write("quadrature/pore_pressure", pressure);
  if (seepage) out.write("quadrature/saturation", sat);
  if (plastic) out.write("quadrature/plastic_strain", strain);
  if (trigger_pore_pressure) out.write("quadrature/pore_pressure_trigger", trigger);
  if (factor_of_safety)
    out.write("strength_reduction/bracket",
              std::vector<double>{factor_of_safety->stable_factor, factor_of_safety->failed_factor});
  out.close();
}

}  // namespace geohazard::fem_init
