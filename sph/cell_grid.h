#pragma once
/// Cell-sorted neighbour search: cells of kernel-support size over the domain box, particles
/// re-sorted by cell (stable counting sort) so that the neighbours of a particle lie in 3 (2D) or
/// 9 (3D) contiguous index ranges. Particles outside the box are marked removed and sort last.

#include <array>
#include <cstdint>
#include <vector>

#include "sph/particles.h"

namespace geohazard::sph {

class CellGrid {
 public:
  /// lower/upper corners of the domain box [m], cell_size >= kernel support [m].
  void setup(int dim, const std::array<double, 3>& lower, const std::array<double, 3>& upper,
             double cell_size);

  /// Sorts particles by cell and rebuilds the cell ranges. Returns the number of particles that
  /// were newly removed because they left the box.
  std::size_t sort(ParticleSet& particles);

  /// Calls f(begin, end) for each contiguous range of particle indices in the cells around
  /// particle i (including its own cell).
  template <typename F>
  void for_each_range(std::size_t i, F&& f) const {
    const std::int32_t c = cell_of_[i];
    const int cx = c % n_[0];
    const int rest = c / n_[0];
    for_each_range_around(cx, rest % n_[1], rest / n_[1], f);
  }

  /// As for_each_range, around the point x (dim coordinates); nothing if x is outside the box.
  template <typename F>
  void for_each_range_at(const double* x, F&& f) const {
    int c[3] = {0, 0, 0};
    for (int d = 0; d < dim_; ++d) {
      const double s = (x[d] - lower_[d]) * inv_cell_size_;
      if (!(s >= 0.0 && s < n_[d])) return;
      c[d] = static_cast<int>(s);
    }
    for_each_range_around(c[0], c[1], c[2], f);
  }

  std::size_t n_cells() const { return start_.empty() ? 0 : start_.size() - 1; }
  const std::array<double, 3>& lower() const { return lower_; }
  const std::array<double, 3>& upper() const { return upper_; }
  double cell_size() const { return cell_size_; }
  /// Cell index of particle i after the last sort.
  std::int32_t cell_of(std::size_t i) const { return cell_of_[i]; }
  /// Bytes held by the grid arrays.
  std::size_t bytes() const;

 private:
  template <typename F>
  void for_each_range_around(int cx, int cy, int cz, F& f) const {
    const int x0 = cx > 0 ? cx - 1 : 0;
    const int x1 = cx + 1 < n_[0] ? cx + 1 : n_[0] - 1;
    const int y0 = cy > 0 ? cy - 1 : 0;
    const int y1 = cy + 1 < n_[1] ? cy + 1 : n_[1] - 1;
    const int z0 = cz > 0 ? cz - 1 : 0;
    const int z1 = cz + 1 < n_[2] ? cz + 1 : n_[2] - 1;
    for (int z = z0; z <= z1; ++z)
      for (int y = y0; y <= y1; ++y) {
        const int row = (z * n_[1] + y) * n_[0];
        f(start_[row + x0], start_[row + x1 + 1]);
      }
  }

  int dim_ = 2;
  std::array<int, 3> n_{{1, 1, 1}};
  std::array<double, 3> lower_{}, upper_{};
  double cell_size_ = 1, inv_cell_size_ = 1;
  std::vector<std::uint32_t> start_;  ///< first particle of each cell, size n_cells + 1
  std::vector<std::int32_t> cell_of_, cell_scratch_;
  std::vector<std::uint32_t> order_, count_;
  /// Per thread and cell: the thread's particle count, then where its next particle goes.
  std::vector<std::uint32_t> thread_count_;
};

}  // namespace geohazard::sph
