#pragma once
/// The soil around a wall particle's mirror image, for the quantities a wall lends from it: the
/// slip walls' velocity (sph/soil_pairs.cc) and the consolidating walls' phi
/// (sph/soil_pore_flow.cc). Each is interpolated over the soil within one spacing of the image
/// point (the kernel with h = dp/2), so that on the lattice it is the one particle at the image,
/// or over the full support when no soil is that close.

#include <cmath>
#include <cstddef>
#include <cstdint>

#include "sph/neighbour_list.h"

namespace geohazard::sph {

/// The point on the wall surface of wall particle i: midway between it and its mirror image
/// (positions x, images: dim values per particle).
inline void wall_surface_point(const double* x, const double* image, std::size_t i, int dim,
                               double* b) {
  for (int d = 0; d < dim; ++d) b[d] = 0.5 * (x[dim * i + d] + image[dim * i + d]);
}

/// Calls visit(j, w_narrow, w) for each soil particle j of wall particle i's image list, with
/// the narrow kernel's and the kernel's weights at its distance from the image (positions x,
/// images: dim values per particle).
template <class K, class Visit>
inline void for_image_soil(const NeighbourList& nl, std::size_t i, const double* image,
                           const double* x, const K& kernel, const K& narrow, Visit&& visit) {
  constexpr int D = K::dimension;
  for (const std::uint32_t* it = nl.image_begin(i); it != nl.image_end(i); ++it) {
    const std::uint32_t j = *it;
    double r2 = 0;
    for (int d = 0; d < D; ++d) {
      const double dx = image[D * i + d] - x[D * j + d];
      r2 += dx * dx;
    }
    const double r = std::sqrt(r2);
    visit(j, narrow.w(r), kernel.w(r));
  }
}

}  // namespace geohazard::sph
