#pragma once
/// ParaView output of the FEM stage through deal.II's DataOut: one .vtu per rank, a .pvtu and
/// fem.pvd, with field names that carry their units.

#include <map>
#include <string>

#include "fem_init/geostatic.h"
#include "fem_init/seepage.h"

namespace geohazard::fem_init {

/// Writes directory/fem_0000.pvtu (+ one .vtu per rank) and directory/fem.pvd: displacement
/// [m] (nodal), cell averages of the effective stress components, mean effective stress p' and
/// deviatoric stress q [Pa], pore pressure [Pa], material id and MPI rank; with a seepage
/// solution also the total head [m] (nodal), pressure head [m] and saturation [-]; after
/// elasto-plastic loading the plastic strain eps_p [-]; after strength reduction the
/// mechanism (fos_displacement [m], fos_plastic_strain [-] of the stable trial nearest failure);
/// with a seepage trigger its total head [m] (nodal) and pore pressure [Pa] (cell averages of
/// trigger_pore_pressure, at the quadrature points of the geostatic stage).
void write_fields(const std::string& directory, const Geostatic& geostatic,
                  const Seepage* seepage, const Seepage* trigger = nullptr,
                  const std::vector<double>* trigger_pore_pressure = nullptr);

/// Writes the state the coupling stage reads, directory/fem_state.h5 (format in
/// fem_init/fem_state.h), gathered on rank 0 with the cells in an order that does not depend on
/// the partition. material_names: physical surface name of each material id; factor_of_safety:
/// the strength reduction's result, or nullptr when the scene computed none;
/// trigger_pore_pressure: the trigger seepage's pore pressure at the quadrature points (layout
/// of Geostatic::pore_pressure), or nullptr.
void write_state(const std::string& directory, const Geostatic& geostatic, const Seepage* seepage,
                 const std::map<unsigned, std::string>& material_names,
                 const FemSettings& settings, const FactorOfSafety* factor_of_safety,
                 const std::vector<double>* trigger_pore_pressure = nullptr);

}  // namespace geohazard::fem_init
