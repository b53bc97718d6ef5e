#pragma once
// Fixtures of the SPH modules' unit tests (water_test.cc, soil_test_support.h): a module's keys
// at their defaults, and a block of n^dim moving particles on the lattice x = (i + 1/2) dp,
// sorted into a cell grid with its neighbour lists.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "core/parameters.h"
#include "sph/cell_grid.h"
#include "sph/module.h"
#include "sph/neighbour_list.h"
#include "sph/particles.h"

namespace geohazard::sph::fixtures {

/// Every key that Module declares at its schema default, then the given values (each must be
/// one of its keys).
template <class Module>
core::Parameters module_parameters(const std::map<std::string, std::string>& values,
                                   const std::string& source) {
  core::ParameterSchema schema;
  Module::declare_parameters(schema);
  std::map<std::string, std::string> v;
  for (const auto& e : schema.entries()) v[e.path()] = e.default_value;
  for (const auto& [key, value] : values) {
    EXPECT_NE(schema.find(key), nullptr) << key;
    v[key] = value;
  }
  return core::Parameters(source, v);
}

struct LatticeBlock {
  Environment env;
  ParticleSet ps;
  CellGrid grid;
  NeighbourList neighbours;
  int n;
  /// Particles at least `layers` lattice rows from every face see a full kernel support.
  bool interior(std::size_t i, int layers) const {
    for (int d = 0; d < env.dim; ++d) {
      const long k = std::lround(ps.data(Field::position)[env.dim * i + d] / env.dp - 0.5);
      if (k < layers || k >= n - layers) return false;
    }
    return true;
  }
  /// Sorts the particles into the grid and rebuilds the lists (after moving them).
  void search() {
    grid.sort(ps);
    neighbours.build(ps, grid, 2.0 * env.h);
  }
};

/// The block with the module's fields, each particle of mass `mass` [kg] and density `density`
/// [kg/m3], in a grid over the box [lower, upper] [m].
inline LatticeBlock make_lattice_block(const Environment& env, const std::vector<Field>& fields,
                                       int n, double mass, double density,
                                       const std::array<double, 3>& lower,
                                       const std::array<double, 3>& upper) {
  LatticeBlock b{env, ParticleSet(env.dim), CellGrid(), NeighbourList(), n};
  for (Field f : fields) b.ps.require(f);
  for (int k = 0; k < (env.dim == 3 ? n : 1); ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const double x[3] = {(i + 0.5) * env.dp, (j + 0.5) * env.dp, (k + 0.5) * env.dp};
        b.ps.add(x, Kind::fluid, 0, mass, density);
      }
  b.grid.setup(env.dim, lower, upper, 2.0 * env.h);
  b.search();
  return b;
}

}  // namespace geohazard::sph::fixtures
