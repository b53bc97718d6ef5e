#pragma once
/// The FEM stage's hand-off to the coupling stage: out/<scene>/fem/fem_state.h5, written by
/// write_state() (fem_init/fem_output.h) and read here without deal.II.
///
/// Cells are the active quadrilaterals of the FEM mesh in an order that does not depend on the
/// number of MPI ranks. Datasets (n cells, m quadrature points per cell, row-major):
///   cells/material_id       int32 [n]        material id (names: attribute "material names")
///   cells/vertices          double [n*4*2]   corners x, y [m], counter-clockwise
///   cells/displacement      double [n*4*2]   u_x, u_y at the corners [m]
///   cells/head              double [n*4]     total head at the corners [m] (steady seepage)
///   quadrature/xy           double [n*m*2]   x, y of the points [m]
///   quadrature/weight       double [n*m]     JxW [m^2]: the weights sum to the area
///   quadrature/stress_eff   double [n*m*4]   sigma'_xx, yy, zz, xy [Pa], tension positive
///   quadrature/pore_pressure double [n*m]    chi p [Pa], compression positive, suction negative
///   quadrature/saturation   double [n*m]     degree of saturation [-] (steady seepage)
///   quadrature/plastic_strain double [n*m]   equivalent plastic strain [-] (elasto-plastic)
///   quadrature/pore_pressure_trigger double [n*m]  chi p of the trigger's second seepage [Pa]
///                                            (fem.seepage.trigger_boundaries)
///   strength_reduction/bracket double [2]    largest stable and smallest failed F of the
///                                            strength reduction [-] (0: none found); only when
///                                            fem.factor_of_safety.enabled
/// Root attributes: "format" = "geohazard-fem-state-1", "cells", "points per cell", "gravity"
/// [m/s^2], "water density" [kg/m^3], "material names" ("id:name;id:name"), and, when the
/// scene wrote it, "scene keys": the JSON object of the keys the state is made from
/// (pipelines/hand_off.h), which `geohazard run --from coupling` compares with the scene.

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace geohazard::fem_init {

struct FemState {
  std::size_t n_cells = 0;
  unsigned points_per_cell = 0;
  double gravity = 0, water_density = 0;
  std::map<int, std::string> material_names;
  std::vector<std::int32_t> material_id;
  std::vector<double> vertices, displacement, head;
  std::vector<double> xy, weight, stress_eff, pore_pressure, saturation, plastic_strain,
      pore_pressure_trigger;
  /// Strength reduction: largest stable and smallest failed factor, both 0 without one.
  double fos_stable = 0, fos_failed = 0;
  bool has_factor_of_safety() const { return fos_stable > 0 || fos_failed > 0; }
  /// The factor of safety, the middle of the bracket (needs both ends).
  double factor_of_safety() const { return 0.5 * (fos_stable + fos_failed); }
};

/// Reads and checks a state file; throws core::InputError naming the file and the dataset for a
/// missing file, another format, or datasets whose sizes do not match the cell count.
FemState read_fem_state(const std::string& path);

}  // namespace geohazard::fem_init
