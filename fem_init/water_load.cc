#include "fem_init/water_load.h"

#include <deal.II/fe/fe_values_extractors.h>

#include <algorithm>

namespace geohazard::fem_init {

using namespace dealii;

void add_water_load(const DoFHandler<2>::active_cell_iterator& cell, FEFaceValues<2>& face_values,
                    const std::map<unsigned, double>& levels, double gamma_w, double factor,
                    Vector<double>& cell_rhs) {
  if (levels.empty() || !cell->at_boundary()) return;
  const FEValuesExtractors::Vector u(0);
  const unsigned n_dofs = cell_rhs.size();
  for (unsigned f = 0; f < cell->n_faces(); ++f) {
    if (!cell->face(f)->at_boundary()) continue;
    const auto level = levels.find(cell->face(f)->boundary_id());
    if (level == levels.end()) continue;
    face_values.reinit(cell, f);
    for (unsigned q = 0; q < face_values.n_quadrature_points; ++q) {
      const double p = gamma_w * std::max(0.0, level->second - face_values.quadrature_point(q)[1]);
      if (p == 0) continue;
      const Tensor<1, 2> traction = -p * face_values.normal_vector(q);
      const double w = factor * face_values.JxW(q);
      for (unsigned i = 0; i < n_dofs; ++i)
        cell_rhs(i) += traction * face_values[u].value(i, q) * w;
    }
  }
}

}  // namespace geohazard::fem_init
