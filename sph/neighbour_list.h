#pragma once
/// Neighbour lists built once per step from the cell grid and shared by every pass of the step
/// (continuity, wall extrapolation, momentum), which all see the same positions. Each fluid
/// particle lists every particle within the kernel support (itself excluded), each wall
/// particle only its fluid neighbours, in cell-range order, so sums over a list run in the same
/// order whatever the thread count. Particles are processed in fixed chunks, each filling its
/// own index buffer: no atomics, and the result does not depend on the schedule.
///
/// When the particles carry Field::wall_image, each wall particle also gets an image list: the
/// fluid particles within the same radius of its mirror image in the wall faces, from which a
/// module interpolates the state the wall particle mirrors (soil free-slip walls).

#include <cstdint>
#include <vector>

#include "sph/cell_grid.h"
#include "sph/particles.h"

namespace geohazard::sph {

class NeighbourList {
 public:
  /// Builds the lists for the active particles within radius [m].
  void build(const ParticleSet& particles, const CellGrid& grid, double radius);
  /// Builds cross lists between two particle sets (two bodies): for each moving particle of
  /// particles, the moving particles of other within radius [m], found through other's grid
  /// (sorted by its last sort()); wall particles and the removed get empty lists.
  void build_cross(const ParticleSet& particles, const ParticleSet& other,
                   const CellGrid& other_grid, double radius);

  const std::uint32_t* begin(std::size_t i) const { return own_.begin(i); }
  const std::uint32_t* end(std::size_t i) const { return own_.end(i); }
  std::size_t size(std::size_t i) const { return own_.count[i]; }
  /// Fluid particles around the image point of wall particle i (empty for other particles and
  /// when the particles carry no Field::wall_image).
  const std::uint32_t* image_begin(std::size_t i) const { return images_.begin(i); }
  const std::uint32_t* image_end(std::size_t i) const { return images_.end(i); }
  /// How often the lists were built: a module that keeps per-entry coefficients while its
  /// particles stand still recomputes them when this changes.
  std::size_t builds() const { return builds_; }
  /// Total number of entries of the own lists (image lists not counted).
  std::size_t n_entries() const;
  /// Bytes held by the lists.
  std::size_t bytes() const;

 private:
  static constexpr int chunk_shift = 10;  ///< 1024 particles per chunk
  struct Lists {
    /// Entries of each chunk of 1024 particles; a chunk's vector is a buffer that holds
    /// used[c] entries (its size is the room it has, grown geometrically and kept).
    std::vector<std::vector<std::uint32_t>> chunks;
    std::vector<std::size_t> used;
    std::vector<std::uint32_t> first;
    std::vector<std::uint16_t> count;
    const std::uint32_t* begin(std::size_t i) const {
      return chunks[i >> chunk_shift].data() + first[i];
    }
    const std::uint32_t* end(std::size_t i) const { return begin(i) + count[i]; }
    std::size_t n_entries() const;
    std::size_t bytes() const;
  };
  /// Fills lists for the active particles (candidates from candidates, which may be
  /// particles itself): centre(i) gives the query point of particle i
  /// (nullptr: an empty list), ranges(i, point, f) calls f(begin, end) on the cell ranges to
  /// search.
  template <class Centre, class Ranges>
  void fill(Lists& lists, const ParticleSet& particles, const ParticleSet& candidates,
            double radius, Centre centre, Ranges ranges);
  Lists own_, images_;
  std::size_t builds_ = 0;
};

}  // namespace geohazard::sph
