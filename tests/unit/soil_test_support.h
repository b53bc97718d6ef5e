#pragma once
// Helpers of the SPH soil module's unit tests (soil_test.cc, soil_pore_flow_test.cc): scene keys
// at their defaults, a 2D/3D environment, a block of soil particles on the lattice.

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <map>
#include <string>

#include "core/parameters.h"
#include "sph/cell_grid.h"
#include "sph/neighbour_list.h"
#include "sph/soil.h"
#include "tests/unit/lattice_block.h"

namespace geohazard::sph::soil_test {

/// Every sph.soil.* key at its schema default, then the given values.
inline core::Parameters soil_parameters(const std::map<std::string, std::string>& values) {
  return fixtures::module_parameters<SoilModule>(values, "soil_test");
}

inline Environment environment(int dim, KernelType kernel = KernelType::wendland_c2, double dp = 0.01) {
  Environment env;
  env.dim = dim;
  env.kernel = kernel;
  env.dp = dp;
  env.h = 1.414 * dp;
  env.gravity = {0, 0, 0};
  return env;
}

/// An n^dim block of soil particles on the lattice x = (i + 1/2) dp, in a grid over [-1, 1] m.
using Block = fixtures::LatticeBlock;

inline Block make_block(const Environment& env, const SoilModule& soil, int n) {
  return fixtures::make_lattice_block(env, soil.fields(), n,
                                     soil.density() * std::pow(env.dp, env.dim), soil.density(),
                                     {{-1, -1, -1}}, {{1, 1, 1}});
}

inline const std::map<std::string, std::string> elastic = {{"sph.soil.model", "elastic"},
                                                    {"sph.soil.initial_stress", "zero"},
                                                    {"sph.soil.artificial_stress", "false"}};

inline std::map<std::string, std::string> with(std::map<std::string, std::string> base,
                                        const std::map<std::string, std::string>& more) {
  for (const auto& [k, v] : more) base[k] = v;
  return base;
}

}  // namespace geohazard::sph::soil_test
