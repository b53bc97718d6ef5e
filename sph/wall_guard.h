#pragma once
/// The wall surfaces as a hard constraint on the moving particles. The dummy-particle walls
/// hold a particle off only through its pressure; one that has lost it (a water particle
/// squeezed between a soil body and the ground, with its density drawn down, pulled into the
/// wall by its own tension) can pass into the wall band and through it. After every drift,
/// each moving particle that lies more than a quarter spacing behind a wall surface (within
/// the wall band) is put back to that depth, and its velocity into the wall is taken away
/// (docs/design.md, "The wall surface as a constraint"). The quarter spacing leaves alone the
/// small overlaps that the walls' pressure resolves by itself (an impact's surge, a grain
/// rolling on the base), so a run the walls hold is not changed at all.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "sph/geometry.h"

namespace geohazard::sph {

class WallGuard {
 public:
  /// The walled tank faces and the wall lines of the geometry, with the wall band of
  /// geometry.wall_layers spacings dp behind each surface.
  WallGuard(const TankGeometry& geometry, double dp);

  /// Puts back the moving particles of the set that lie deeper than dp/4 behind a surface
  /// (and within the band): each to the point dp/4 behind the closest point of the surface,
  /// along the surface's normal, with the velocity component into the wall removed.
  /// Independent per particle, so the same on any number of threads. Returns how many were
  /// put back.
  std::size_t apply(ParticleSet& particles) const;

 private:
  /// Segments of one wall line per square cell of side band_ over the line's box grown by the
  /// band: those that come within the band of the cell (the candidates of closest_point).
  struct LineCells {
    double lower[2] = {0, 0};
    long n[2] = {0, 0};
    std::vector<std::uint32_t> start;     ///< per cell, into segments; n[0] n[1] + 1 entries
    std::vector<std::uint32_t> segments;  ///< segment indices, cell by cell
  };
  /// Corrects x and v against the tank faces and the lines; true when it moved the particle.
  bool guard(double* x, double* v) const;

  const TankGeometry& geometry_;
  double band_;   ///< wall band: wall_layers dp [m]
  double depth_;  ///< how far behind a surface a particle may go: dp / 4 [m]
  /// Per axis, the box a particle may take without a check: the tank grown by depth_ at its
  /// walled faces, unbounded at the open ones [m].
  double clear_lower_[3], clear_upper_[3];
  std::vector<LineCells> cells_;
};

}  // namespace geohazard::sph
