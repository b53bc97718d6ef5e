#include "sph/neighbour_list.h"

#include <stdexcept>

namespace geohazard::sph {

namespace {
/// Appends the neighbours of particle i around the point xc to list: candidates of the cell
/// ranges around xc (for_ranges calls its argument with each) are first copied, then kept or
/// dropped without a branch (the test result advances the write index). A wall particle keeps
/// fluid particles only, a fluid one every other one.
template <int D, class Ranges>
void append_neighbours(std::size_t i, const double* xc, const double* x, const std::int32_t* kind,
                       Ranges for_ranges, double r2max, std::vector<std::uint32_t>& list) {
  const bool wall_i = kind[i] == Kind::wall;
  double xi[3] = {0, 0, 0};
  for (int d = 0; d < D; ++d) xi[d] = xc[d];
  for_ranges([&](std::uint32_t b, std::uint32_t e) {
    const std::size_t base = list.size();
    list.resize(base + (e - b));
    std::uint32_t* out = list.data() + base;
    std::size_t k = 0;
    auto distance2 = [&](std::uint32_t j) {
      double r2 = 0;
      for (int d = 0; d < D; ++d) {
        const double dx = xi[d] - x[D * j + d];
        r2 += dx * dx;
      }
      return r2;
    };
    if (wall_i) {
      for (std::uint32_t j = b; j < e; ++j) {
        out[k] = j;
        k += (distance2(j) < r2max) & (kind[j] == Kind::fluid);
      }
    } else {
      for (std::uint32_t j = b; j < e; ++j) {
        out[k] = j;
        k += (distance2(j) < r2max) & (j != i);
      }
    }
    list.resize(base + k);
  });
}
}  // namespace

template <class Centre, class Ranges>
void NeighbourList::fill(Lists& lists, const ParticleSet& ps, double radius, Centre centre,
                         Ranges ranges) {
  const std::size_t n = ps.n_active();
  const int dim = ps.dim();
  const double* x = ps.data(Field::position);
  const std::int32_t* kind = ps.kind();
  const double r2max = radius * radius;
  const std::size_t n_chunks = (n >> chunk_shift) + 1;
  if (lists.chunks.size() < n_chunks) lists.chunks.resize(n_chunks);
  lists.first.resize(n);
  lists.count.resize(n);
  bool overflow = false;

#pragma omp parallel for schedule(dynamic, 1) reduction(|| : overflow)
  for (std::size_t c = 0; c < n_chunks; ++c) {
    // Work on a local vector: the vector objects of neighbouring chunks share cache lines, and
    // growing them in place from two threads made the build not scale at all.
    std::vector<std::uint32_t> list = std::move(lists.chunks[c]);
    list.clear();
    const std::size_t i0 = c << chunk_shift;
    const std::size_t i1 = std::min(n, (c + 1) << chunk_shift);
    for (std::size_t i = i0; i < i1; ++i) {
      const std::size_t start = list.size();
      lists.first[i] = static_cast<std::uint32_t>(start);
      const double* xc = centre(i);
      if (xc) {
        const auto for_ranges = [&](auto&& f) { ranges(i, xc, f); };
        if (dim == 2)
          append_neighbours<2>(i, xc, x, kind, for_ranges, r2max, list);
        else
          append_neighbours<3>(i, xc, x, kind, for_ranges, r2max, list);
      }
      const std::size_t count = list.size() - start;
      overflow = overflow || count > 65535;
      lists.count[i] = static_cast<std::uint16_t>(count);
    }
    lists.chunks[c] = std::move(list);
  }
  if (overflow) throw std::runtime_error("neighbour list: more than 65535 neighbours of a particle");
}

void NeighbourList::build(const ParticleSet& ps, const CellGrid& grid, double radius) {
  const int dim = ps.dim();
  const double* x = ps.data(Field::position);
  const std::int32_t* kind = ps.kind();
  // A particle's own list comes from the cells around its own cell.
  fill(
      own_, ps, radius,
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
      images_, ps, radius,
      [&](std::size_t i) -> const double* {
        return kind[i] == Kind::wall ? image + dim * i : nullptr;
      },
      [&](std::size_t, const double* xc, auto& f) { grid.for_each_range_at(xc, f); });
}

std::size_t NeighbourList::Lists::n_entries() const {
  std::size_t s = 0;
  for (const auto& c : chunks) s += c.size();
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
