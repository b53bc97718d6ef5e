#include "sph/neighbour_list.h"

#include <algorithm>
#include <sstream>
#include <stdexcept>

#include "core/error.h"

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace geohazard::sph {

namespace {
#if defined(__AVX2__)
/// Shuffles that move the kept 32-bit lanes of a 4-lane vector to its front, for each keep mask.
struct PackTable {
  alignas(16) std::uint8_t shuffle[16][16];
  constexpr PackTable() : shuffle() {
    for (int mask = 0; mask < 16; ++mask) {
      int out = 0;
      for (int lane = 0; lane < 4; ++lane)
        if (mask & (1 << lane)) {
          for (int b = 0; b < 4; ++b) shuffle[mask][4 * out + b] = static_cast<std::uint8_t>(4 * lane + b);
          ++out;
        }
      for (; out < 4; ++out)
        for (int b = 0; b < 4; ++b) shuffle[mask][4 * out + b] = 0x80;  // zero
    }
  }
};
constexpr PackTable pack_table;

/// The 2D candidates j in [b, e) of particle i around (xi0, xi1), four at a time: the squared
/// distances as the scalar code forms them (dx^2 + dy^2, each product rounded), the keep flags
/// as a 4-bit mask, and the kept indices left-packed and stored at out. Returns the next
/// candidate for the scalar tail; out[k] advances by the kept count. The store writes four
/// lanes at out + k with k <= j - b, so it stays inside the room reserved for the range.
inline std::uint32_t append_neighbours_2d_avx2(std::size_t i, bool wall_i, double xi0,
                                               double xi1, const double* x,
                                               const std::int32_t* kind, double r2max,
                                               std::uint32_t b, std::uint32_t e,
                                               std::uint32_t* out, std::size_t& k_out) {
  std::size_t k = k_out;  // in a register: through the reference it would round-trip memory
  const __m256d centre = _mm256_setr_pd(xi0, xi1, xi0, xi1);
  const __m256d limit = _mm256_set1_pd(r2max);
  const __m128i lanes = _mm_setr_epi32(0, 1, 2, 3);
  const __m128i fluid = _mm_set1_epi32(Kind::fluid);
  std::uint32_t j = b;
  for (; j + 4 <= e; j += 4) {
    __m256d d01 = _mm256_sub_pd(centre, _mm256_loadu_pd(x + 2 * std::size_t(j)));
    __m256d d23 = _mm256_sub_pd(centre, _mm256_loadu_pd(x + 2 * std::size_t(j) + 4));
    d01 = _mm256_mul_pd(d01, d01);
    d23 = _mm256_mul_pd(d23, d23);
    // hadd gives (r2_j, r2_j+2, r2_j+1, r2_j+3); the permute restores the lane order.
    const __m256d r2 = _mm256_permute4x64_pd(_mm256_hadd_pd(d01, d23), 0xD8);
    unsigned keep = static_cast<unsigned>(_mm256_movemask_pd(_mm256_cmp_pd(r2, limit, _CMP_LT_OQ)));
    if (wall_i) {
      const __m128i kinds = _mm_loadu_si128(reinterpret_cast<const __m128i*>(kind + j));
      keep &= static_cast<unsigned>(_mm_movemask_ps(_mm_castsi128_ps(_mm_cmpeq_epi32(kinds, fluid))));
    } else {
      const std::size_t self = i - j;  // wraps to a large value when i < j
      keep &= self < 4 ? ~(1u << self) : ~0u;
    }
    const __m128i index = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(j)), lanes);
    const __m128i packed = _mm_shuffle_epi8(
        index, _mm_load_si128(reinterpret_cast<const __m128i*>(pack_table.shuffle[keep])));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(out + k), packed);
    k += static_cast<std::size_t>(__builtin_popcount(keep));
  }
  k_out = k;
  return j;
}
#endif

/// Appends the neighbours of particle i around the point xc to list (a buffer holding `size`
/// entries): candidates of the cell ranges around xc (for_ranges calls its argument with each)
/// are first copied, then kept or dropped without a branch (the test result advances the write
/// index). With fluid_only (a wall particle, or a particle of another set) only fluid
/// candidates are kept, otherwise every one but i itself.
template <int D, class Ranges>
void append_neighbours(std::size_t i, bool wall_i, const double* xc, const double* x,
                       const std::int32_t* kind, Ranges for_ranges, double r2max,
                       std::vector<std::uint32_t>& list, std::size_t& size) {
  double xi[3] = {0, 0, 0};
  for (int d = 0; d < D; ++d) xi[d] = xc[d];
  for_ranges([&](std::uint32_t b, std::uint32_t e) {
    // Room for every candidate, grown geometrically; resize() would zero the entries first.
    if (list.size() < size + (e - b))
      list.resize(std::max<std::size_t>(2 * list.size(), size + (e - b)));
    std::uint32_t* out = list.data() + size;
    std::size_t k = 0;
    std::uint32_t first = b;  // first candidate left for the scalar loops
#if defined(__AVX2__)
    if constexpr (D == 2)
      first = append_neighbours_2d_avx2(i, wall_i, xi[0], xi[1], x, kind, r2max, b, e, out, k);
#endif
    auto distance2 = [&](std::uint32_t j) {
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        const double dx = xi[d] - x[D * j + d];
        r2 += dx * dx;
      }
      return r2;
    };
    if (wall_i) {
      for (std::uint32_t j = first; j < e; ++j) {
        out[k] = j;
        k += (distance2(j) < r2max) & (kind[j] == Kind::fluid);
      }
    } else {
      for (std::uint32_t j = first; j < e; ++j) {
        out[k] = j;
        k += (distance2(j) < r2max) & (j != i);
      }
    }
    size += k;
  });
}
}  // namespace

template <class Centre, class Ranges>
void NeighbourList::fill(Lists& lists, const ParticleSet& ps, const ParticleSet& candidates,
                         double radius, Centre centre, Ranges ranges) {
  const std::size_t n = ps.n_active();
  const int dim = ps.dim();
  const bool cross = &ps != &candidates;
  const std::int32_t* own_kind = ps.kind();
  const double* x = candidates.data(Field::position);
  const std::int32_t* kind = candidates.kind();
  const double r2max = radius * radius;
  const std::size_t n_chunks = (n >> chunk_shift) + 1;
  if (lists.chunks.size() < n_chunks) lists.chunks.resize(n_chunks);
  lists.used.assign(lists.chunks.size(), 0);
  lists.first.resize(n);
  lists.count.resize(n);
  // The first particle of each chunk whose list would not fit its 16-bit count, and its count.
  constexpr std::size_t none = ~std::size_t(0);
  std::vector<std::size_t> overflow_at(n_chunks, none), overflow_count(n_chunks, 0);

#pragma omp parallel for schedule(dynamic, 1)
  for (std::size_t c = 0; c < n_chunks; ++c) {
    // Work on a local vector: the vector objects of neighbouring chunks share cache lines, and
    // growing them in place from two threads made the build not scale at all.
    // The vector is used as a buffer: its size is the capacity in use, `size` the entries.
    std::vector<std::uint32_t> list = std::move(lists.chunks[c]);
    std::size_t size = 0;
    const std::size_t i0 = c << chunk_shift;
    const std::size_t i1 = std::min(n, (c + 1) << chunk_shift);
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t start = size;
      lists.first[i] = static_cast<std::uint32_t>(start);
      const double* xc = centre(i);
      if (xc) {
        const auto for_ranges = [&](auto&& f) { ranges(i, xc, f); };
        const bool fluid_only = cross || own_kind[i] == Kind::wall;
        if (dim == 2)
          append_neighbours<2>(i, fluid_only, xc, x, kind, for_ranges, r2max, list, size);
        else
          append_neighbours<3>(i, fluid_only, xc, x, kind, for_ranges, r2max, list, size);
      }
      const std::size_t count = size - start;
      if (count > 65535 && overflow_at[c] == none) {
        overflow_at[c] = i;
        overflow_count[c] = count;
      }
      lists.count[i] = static_cast<std::uint16_t>(count);
    }
    lists.used[c] = size;
    lists.chunks[c] = std::move(list);
  }
  for (std::size_t c = 0; c < n_chunks; ++c) {
    if (overflow_at[c] == none) continue;
    // The first such particle (chunks in index order): where it is and how many it has.
    const std::size_t i = overflow_at[c];
    std::ostringstream m;
    m << "particle " << ps.id()[i] << " at (";
    for (int d = 0; d < dim; ++d) m << (d ? ", " : "") << ps.data(Field::position)[dim * i + d];
    m << ") m has " << overflow_count[c] << " neighbours within " << radius
      << " m, more than the neighbour lists hold (65535): the particles are packed far closer "
         "than their spacing (a collapse of the spacing or a blow-up)";
    throw core::NumericalError(m.str());
  }
}

void NeighbourList::build(const ParticleSet& ps, const CellGrid& grid, double radius) {
  ++builds_;
  const int dim = ps.dim();
  const double* x = ps.data(Field::position);
  const std::int32_t* kind = ps.kind();
  // A particle's own list comes from the cells around its own cell.
  fill(
      own_, ps, ps, radius,
      [&](std::size_t i) -> const double* {
        return kind[i] == Kind::fluid || kind[i] == Kind::wall ? x + dim * i : nullptr;
      },
      [&](std::size_t i, const double*, auto& f) { grid.for_each_range(i, f); });
  if (!ps.has(Field::wall_image)) {
    images_ = Lists();
    return;
  }
  const double* image = ps.data(Field::wall_image);
  fill(
      images_, ps, ps, radius,
      [&](std::size_t i) -> const double* {
        return kind[i] == Kind::wall ? image + dim * i : nullptr;
      },
      [&](std::size_t, const double* xc, auto& f) { grid.for_each_range_at(xc, f); });
}

void NeighbourList::build_cross(const ParticleSet& ps, const ParticleSet& other,
                                const CellGrid& other_grid, double radius) {
  ++builds_;
  const int dim = ps.dim();
  const double* x = ps.data(Field::position);
  const std::int32_t* kind = ps.kind();
  fill(
      own_, ps, other, radius,
      [&](std::size_t i) -> const double* { return kind[i] == Kind::fluid ? x + dim * i : nullptr; },
      [&](std::size_t, const double* xc, auto& f) { other_grid.for_each_range_at(xc, f); });
  images_ = Lists();
}

std::size_t NeighbourList::Lists::n_entries() const {
  std::size_t s = 0;
  for (const std::size_t u : used) s += u;
  return s;
}

std::size_t NeighbourList::Lists::bytes() const {
  std::size_t s =
      first.capacity() * sizeof(std::uint32_t) + count.capacity() * sizeof(std::uint16_t);
  for (const auto& c : chunks) s += c.capacity() * sizeof(std::uint32_t);
  return s;
}

std::size_t NeighbourList::n_entries() const { return own_.n_entries(); }

std::size_t NeighbourList::bytes() const { return own_.bytes() + images_.bytes(); }

}  // namespace geohazard::sph
