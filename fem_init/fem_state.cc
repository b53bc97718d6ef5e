#include "fem_init/fem_state.h"

#include "core/error.h"
#include "core/hdf5_file.h"
#include "core/parameters.h"

namespace geohazard::fem_init {

FemState read_fem_state(const std::string& path) {
  const core::Hdf5Reader in(path);
  if (!in.has("cells/material_id"))
    throw core::InputError(path, "cells/material_id", "not a geohazard FEM state file");
  if (in.text_attribute("format") != "geohazard-fem-state-1")
    throw core::InputError(path, "format", "unknown format '" + in.text_attribute("format") +
                                               "' (expected geohazard-fem-state-1)");
  FemState s;
  s.n_cells = static_cast<std::size_t>(in.int_attribute("cells"));
  s.points_per_cell = static_cast<unsigned>(in.int_attribute("points per cell"));
  s.gravity = in.real_attribute("gravity");
  s.water_density = in.real_attribute("water density");
  for (const auto& item : core::split_trimmed(in.text_attribute("material names"), ';')) {
    const auto colon = item.find(':');
    if (colon == std::string::npos) continue;
    s.material_names[std::stoi(item.substr(0, colon))] = item.substr(colon + 1);
  }
  const std::size_t n = s.n_cells, m = s.n_cells * s.points_per_cell;
  auto real = [&](const char* name, std::size_t size, bool optional) {
    if (optional && !in.has(name)) return std::vector<double>{};
    std::vector<double> v = in.read_real(name);
    if (v.size() != size)
      throw core::InputError(path, name, "holds " + std::to_string(v.size()) + " values, " +
                                             std::to_string(size) + " expected");
    return v;
  };
  s.material_id = in.read_int("cells/material_id");
  if (s.material_id.size() != n)
    throw core::InputError(path, "cells/material_id", "size does not match the cell count");
  s.vertices = real("cells/vertices", n * 8, false);
  s.displacement = real("cells/displacement", n * 8, false);
  s.head = real("cells/head", n * 4, true);
  s.xy = real("quadrature/xy", m * 2, false);
  s.weight = real("quadrature/weight", m, false);
  s.stress_eff = real("quadrature/stress_eff", m * 4, false);
  s.pore_pressure = real("quadrature/pore_pressure", m, false);
  s.saturation = real("quadrature/saturation", m, true);
  s.plastic_strain = real("quadrature/plastic_strain", m, true);
  s.pore_pressure_trigger = real("quadrature/pore_pressure_trigger", m, true);
  const std::vector<double> bracket = real("strength_reduction/bracket", 2, true);
  if (!bracket.empty()) s.fos_stable = bracket[0], s.fos_failed = bracket[1];
  return s;
}

}  // namespace geohazard::fem_init
