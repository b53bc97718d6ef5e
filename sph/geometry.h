#pragma once
/// Scene geometry of a stand-alone SPH scene: a rectangular tank whose chosen faces carry fixed
/// dummy-particle walls, and fluid blocks filled on the particle lattice. (Scenes seeded from a
/// FEM mesh get their particles from the coupling stage instead.)

#include <array>
#include <string>
#include <vector>

#include "sph/particles.h"

namespace geohazard::core {
class ParameterSchema;
class Parameters;
}  // namespace geohazard::core

namespace geohazard::sph {

struct Box {
  std::array<double, 3> lower{}, upper{};
};

struct TankGeometry {
  int dim = 2;
  Box tank;                      ///< inner faces of the walls [m]
  std::array<bool, 6> walled{};  ///< faces: -x, +x, -y, +y, -z, +z (the last axis is vertical)
  std::vector<Box> fluid;        ///< fluid blocks [m]
  int wall_layers = 3;           ///< dummy particle layers behind each wall
  Box domain;                    ///< particles leaving it are removed [m]
  bool hydrostatic = true;       ///< initial pressure rho g depth below each block's top
};

void declare_geometry_parameters(core::ParameterSchema& schema);

/// Reads and checks the geometry for particle spacing dp [m] and kernel support [m]; throws
/// InputError naming the key.
TankGeometry read_geometry(const core::Parameters& prm, int dim, double dp, double support);

/// Fills particles: fluid on the lattice x = tank.lower + (i + 1/2) dp, walls behind the walled
/// faces; mass = rho0 dp^dim; pressure (if allocated) hydrostatic for rest density rho0 [kg/m3]
/// and gravity magnitude g [m/s2]. Returns the deepest fluid column [m].
double fill_particles(const TankGeometry& geometry, double dp, double rho0, double g,
                      ParticleSet& particles);

/// Writes the wall fields the particles carry, for every wall particle:
/// - Field::wall_normal: the sum of the inward unit normals of the tank faces the particle lies
///   behind (components -1, 0, 1; a corner particle has two or three non-zero components, one
///   per face);
/// - Field::wall_image: its mirror image in those faces (x_d -> 2 f_d - x_d on each such face
///   f_d), a point inside the tank; on the initial lattice a fluid lattice point.
void fill_wall_fields(const TankGeometry& geometry, ParticleSet& particles);

}  // namespace geohazard::sph
