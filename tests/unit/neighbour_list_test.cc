// Neighbour lists (sph/neighbour_list.h) against brute force: every fluid particle lists exactly
// the active particles closer than the radius except itself, every wall particle exactly its fluid
// ones, in ascending index order (the cell ranges ascend), whatever the thread count. Particles
// are placed so that many pairs lie within rounding of the radius, where a vectorised distance
// that rounded differently from the scalar one would keep or drop a different pair.
#include "sph/neighbour_list.h"

#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <random>
#include <vector>

#include "sph/cell_grid.h"
#include "sph/particles.h"

using namespace geohazard::sph;

namespace {

constexpr double radius = 0.1;
constexpr double dp = 0.5 * radius;

/// Lattice points per direction.
int lattice_points(int dim) { return dim == 2 ? 40 : 12; }

/// Squared distance of particles i and j, formed as the list builder's scalar code forms it.
double distance2(const ParticleSet& ps, std::size_t i, std::size_t j) {
  const int dim = ps.dim();
  const double* x = ps.data(Field::position);
  double r2 = 0;
  for (int d = 0; d < dim; ++d) {
    const double dx = x[dim * i + d] - x[dim * j + d];
    r2 += dx * dx;
  }
  return r2;
}

/// A lattice of spacing dp = radius / 2 (so that lattice pairs lie at exactly the radius and at
/// multiples of it) with every second particle jittered, kinds fluid or wall at random.
ParticleSet particles(int dim, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> jitter(-0.02 * radius, 0.02 * radius);
  ParticleSet ps(dim);
  const int n = lattice_points(dim);
  for (int k = 0; k < (dim == 3 ? n : 1); ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        double x[3] = {(i + 0.5) * dp, (j + 0.5) * dp, (k + 0.5) * dp};
        if ((i + j + k) % 2)
          for (int d = 0; d < dim; ++d) x[d] += jitter(rng);
        ps.add(x, rng() % 5 == 0 ? Kind::wall : Kind::fluid, 0, 1.0, 1000.0);
      }
  return ps;
}

/// The list particle i should have: ascending indices within the radius, itself excluded, fluid
/// ones only for a wall particle.
std::vector<std::uint32_t> brute_force(const ParticleSet& ps, std::size_t i) {
  std::vector<std::uint32_t> out;
  for (std::size_t j = 0; j < ps.n_active(); ++j) {
    if (j == i) continue;
    if (ps.kind()[i] == Kind::wall && ps.kind()[j] != Kind::fluid) continue;
    if (distance2(ps, i, j) < radius * radius) out.push_back(static_cast<std::uint32_t>(j));
  }
  return out;
}

void expect_lists_exact(int dim) {
  ParticleSet ps = particles(dim, 7u + dim);
  CellGrid grid;
  const double size = lattice_points(dim) * dp;
  grid.setup(dim, {{0, 0, 0}}, {{size, size, dim == 3 ? size : 1.0}}, radius);
  grid.sort(ps);
  ASSERT_EQ(ps.n_active(), ps.size());
  std::size_t entries = 0, near_radius = 0;
  const int threads_before = omp_get_max_threads();
  for (int threads : {1, 2}) {
    omp_set_num_threads(threads);
    NeighbourList nl;
    nl.build(ps, grid, radius);
    for (std::size_t i = 0; i < ps.n_active(); ++i) {
      const std::vector<std::uint32_t> expected = brute_force(ps, i);
      const std::vector<std::uint32_t> got(nl.begin(i), nl.end(i));
      ASSERT_EQ(got, expected) << "particle " << i << ", " << threads << " thread(s)";
      if (threads == 1) {
        entries += got.size();
        for (std::size_t j = 0; j < ps.n_active(); ++j)
          near_radius += std::abs(distance2(ps, i, j) - radius * radius) < 1e-12;
      }
    }
    EXPECT_EQ(nl.n_entries(), entries);
  }
  omp_set_num_threads(threads_before);
  // Not vacuous: the lists are full, and many pairs sit on the radius itself.
  EXPECT_GT(entries, 8 * ps.size());
  EXPECT_GT(near_radius, ps.size() / 2);
}

}  // namespace

TEST(NeighbourList, EqualsBruteForceIn2D) { expect_lists_exact(2); }

TEST(NeighbourList, EqualsBruteForceIn3D) { expect_lists_exact(3); }
