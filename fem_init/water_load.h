#pragma once
/// The load of free water standing on the ground (a reservoir, a pond, ponded leachate): on a
/// boundary curve under a free water level Z the water presses with p_w = rho_w g (Z - y) where
/// y < Z, normal to the face, so the total traction there is -p_w n (fem.water_loads). With the
/// pore pressure of the same level at the face, the effective traction vanishes, as it does
/// under water; without the load the weak form leaves the total traction zero and the face
/// would carry the pore pressure as an effective tension.

#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/vector.h>

#include <map>

namespace geohazard::fem_init {

/// Adds factor times the work of the water load on the faces of cell that lie on a boundary of
/// levels (boundary id -> free water level Z [m]) to cell_rhs (the cell's displacement dofs, two
/// components). face_values needs values, normals, quadrature points and JxW; gamma_w =
/// rho_w g [N/m^3]. Does nothing for a cell off those boundaries.
void add_water_load(const dealii::DoFHandler<2>::active_cell_iterator& cell,
                    dealii::FEFaceValues<2>& face_values, const std::map<unsigned, double>& levels,
                    double gamma_w, double factor, dealii::Vector<double>& cell_rhs);

}  // namespace geohazard::fem_init
