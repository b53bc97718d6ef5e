#pragma once
/// Seeding of SPH particles in the cells of the FEM state and mapping of its fields onto them
/// (the coupling stage). Each lattice point x = origin + (i + 1/2) dp inside a cell of a moving
/// material becomes a particle of that material; its effective stress and pore pressure come
/// from a linear least-squares fit through the quadrature points of the cell that holds it (no
/// smoothing across cells, so the jump at a material interface stays sharp, and a linear field,
/// the geostatic stress of a layer, is reproduced exactly). Reads fem_init/fem_state.h only: no
/// deal.II.

#include <array>
#include <cstdint>
#include <map>
#include <vector>

#include "fem_init/fem_state.h"

namespace geohazard::coupling {

/// Finds the cell of a FEM state that holds a point: the cells' bounding boxes binned on a
/// uniform grid, so a query tests the few cells of one bin, never all of them.
class CellLocator {
 public:
  explicit CellLocator(const fem_init::FemState& state);
  /// The first cell in state order that holds (x, y) [m], its boundary included; -1 if none.
  /// A point on an edge shared by two cells so belongs to exactly one of them.
  long find(double x, double y) const;

 private:
  const fem_init::FemState& state_;
  std::array<double, 2> lower_{}, size_{};
  std::array<long, 2> n_{};
  std::vector<std::uint32_t> start_, cells_;  ///< cells of bin b: cells_[start_[b], start_[b+1])
};

struct SeedOptions {
  double dp = 0.01;                      ///< lattice spacing Delta x [m]
  std::array<double, 2> origin{{0, 0}};  ///< lattice origin (the SPH tank's lower corner) [m]
  std::map<int, std::int32_t> moving;    ///< FEM material id -> SPH material index
  std::map<int, double> density;         ///< FEM material id -> bulk density [kg/m3]
};

/// The seeded particles, in lattice order (rows from the bottom, left to right).
struct SeededParticles {
  std::vector<double> position;           ///< x, y per particle [m]
  std::vector<std::int32_t> material;     ///< SPH material index
  std::vector<std::int32_t> fem_material; ///< FEM material id
  std::vector<double> stress;             ///< xx, yy, zz, xy, yz, xz per particle [Pa], tension +
  std::vector<double> pore_pressure;      ///< one per particle, if the state has it [Pa]
  /// The trigger seepage's pore pressure, one per particle, if the state has it [Pa].
  std::vector<double> pore_pressure_trigger;
  /// Equivalent plastic strain of the FEM state, the mean of the particle's cell (so the
  /// plastic zone keeps the cells' outline), if the state has it (elasto-plastic) [-].
  std::vector<double> plastic_strain;
  std::vector<double> mass;               ///< per metre of thickness [kg/m]
  /// Per moving FEM material: the FEM mass (density times the area of its cells) [kg/m].
  std::map<int, double> fem_mass;
  std::size_t size() const { return material.size(); }
};

/// The ground of the moving body as polylines (x0, y0, x1, y1, ... per line, closed when the last
/// point repeats the first), oriented like geometry.wall_lines, the rigid material on the right
/// of the direction of travel: every edge of a rigid cell that a moving cell shares, and every
/// edge of a rigid cell on the outer boundary of the mesh that faces up (the runout path over
/// the rigid ground beyond the moving body). The base and the sides of the mesh are left out.
std::vector<std::vector<double>> ground_lines(const fem_init::FemState& state,
                                              const std::vector<int>& rigid_ids);

/// Seeds and maps. The mass of each material's particles is its FEM mass shared equally, so
/// that the particles carry the mass of the mesh, not that of the lattice points' squares.
SeededParticles seed_particles(const fem_init::FemState& state, const SeedOptions& options);

}  // namespace geohazard::coupling
