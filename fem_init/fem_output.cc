#include "fem_init/fem_output.h"

#include <deal.II/base/mpi.h>
#include <deal.II/numerics/data_out.h>

#include <cmath>
#include <fstream>

#include "core/files.h"

namespace geohazard::fem_init {

using namespace dealii;

void write_fields(const std::string& directory, const Geostatic& geostatic,
                  const Seepage* seepage) {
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

}  // namespace geohazard::fem_init
