#include "sph/wall_guard.h"

#include <algorithm>
#include <cmath>

namespace geohazard::sph {

WallGuard::WallGuard(const TankGeometry& geometry, double dp)
    : geometry_(geometry), band_(geometry.wall_layers * dp), depth_(0.25 * dp) {
  for (int d = 0; d < 3; ++d) {
    clear_lower_[d] =
        d < geometry.dim && geometry.walled[2 * d] ? geometry.tank.lower[d] - depth_ : -1e300;
    clear_upper_[d] =
        d < geometry.dim && geometry.walled[2 * d + 1] ? geometry.tank.upper[d] + depth_ : 1e300;
  }
  for (const Polyline& line : geometry_.wall_lines) {
    LineCells c;
    double hi[2] = {-1e300, -1e300};
    c.lower[0] = c.lower[1] = 1e300;
    for (const auto& p : line.points)
      for (int d = 0; d < 2; ++d) {
        c.lower[d] = std::min(c.lower[d], p[d] - band_);
        hi[d] = std::max(hi[d], p[d] + band_);
      }
    for (int d = 0; d < 2; ++d)
      c.n[d] = std::max(1L, static_cast<long>(std::ceil((hi[d] - c.lower[d]) / band_)));
    // A segment is a candidate of every cell its box grown by the band overlaps.
    std::vector<std::vector<std::uint32_t>> per_cell(static_cast<std::size_t>(c.n[0] * c.n[1]));
    for (std::size_t s = 0; s < line.n_segments(); ++s) {
      const Point2 &a = line.start(s), &b = line.end(s);
      long lo_cell[2], hi_cell[2];
      for (int d = 0; d < 2; ++d) {
        const double lo = std::min(a[d], b[d]) - band_, up = std::max(a[d], b[d]) + band_;
        lo_cell[d] =
            std::clamp(static_cast<long>(std::floor((lo - c.lower[d]) / band_)), 0L, c.n[d] - 1);
        hi_cell[d] =
            std::clamp(static_cast<long>(std::floor((up - c.lower[d]) / band_)), 0L, c.n[d] - 1);
      }
      for (long j = lo_cell[1]; j <= hi_cell[1]; ++j)
        for (long i = lo_cell[0]; i <= hi_cell[0]; ++i)
          per_cell[static_cast<std::size_t>(j * c.n[0] + i)].push_back(
              static_cast<std::uint32_t>(s));
    }
    c.start.assign(1, 0);
    for (const auto& list : per_cell) {
      c.segments.insert(c.segments.end(), list.begin(), list.end());
      c.start.push_back(static_cast<std::uint32_t>(c.segments.size()));
    }
    cells_.push_back(std::move(c));
  }
}

bool WallGuard::guard(double* x, double* v) const {
  const TankGeometry& g = geometry_;
  const int dim = g.dim;
  bool moved = false;
  // Tank faces: deeper than depth_ behind a walled face, within the band, and inside the
  // walled region along the other axes (past an open face the particle has left the tank,
  // not entered a wall).
  bool beside = true;
  for (int e = 0; e < dim; ++e)
    beside &= x[e] >= g.tank.lower[e] - (g.walled[2 * e] ? band_ : 0.0) &&
              x[e] <= g.tank.upper[e] + (g.walled[2 * e + 1] ? band_ : 0.0);
  if (beside)
    for (int d = 0; d < dim; ++d) {
      if (g.walled[2 * d] && x[d] < g.tank.lower[d] - depth_) {
        x[d] = g.tank.lower[d] - depth_;
        v[d] = std::max(v[d], 0.0);
        moved = true;
      }
      if (g.walled[2 * d + 1] && x[d] > g.tank.upper[d] + depth_) {
        x[d] = g.tank.upper[d] + depth_;
        v[d] = std::min(v[d], 0.0);
        moved = true;
      }
    }
  for (std::size_t k = 0; k < cells_.size(); ++k) {
    const LineCells& c = cells_[k];
    long cell[2];
    bool inside_grid = true;
    for (int d = 0; d < 2; ++d) {
      cell[d] = static_cast<long>(std::floor((x[d] - c.lower[d]) / band_));
      inside_grid &= cell[d] >= 0 && cell[d] < c.n[d];
    }
    if (!inside_grid) continue;
    const std::size_t ci = static_cast<std::size_t>(cell[1] * c.n[0] + cell[0]);
    const std::uint32_t begin = c.start[ci], count = c.start[ci + 1] - begin;
    if (count == 0) continue;
    const Polyline& line = g.wall_lines[k];
    const ClosestPoint p = closest_point(line, {x[0], x[1]}, c.segments.data() + begin, count);
    // A particle put back earlier lies at depth_ to rounding: it is not put back again.
    if (p.signed_distance >= -depth_ * (1 + 1e-9) || p.distance >= band_) continue;
    // Past an open end the particle is beyond the line, not behind it.
    const long last = static_cast<long>(line.points.size()) - 1;
    if (!line.closed && p.at_vertex && (p.vertex == 0 || p.vertex == last)) continue;
    x[0] = p.p[0] - depth_ * p.normal[0];
    x[1] = p.p[1] - depth_ * p.normal[1];
    const double vn = v[0] * p.normal[0] + v[1] * p.normal[1];
    if (vn < 0)
      for (int d = 0; d < 2; ++d) v[d] -= vn * p.normal[d];
    moved = true;
  }
  return moved;
}

std::size_t WallGuard::apply(ParticleSet& particles) const {
  const int dim = geometry_.dim;
  const std::size_t n = particles.n_active();
  double* x = particles.data(Field::position);
  double* v = particles.data(Field::velocity);
  const std::int32_t* kind = particles.kind();
  const bool lines = !cells_.empty();
  const double l0 = clear_lower_[0], l1 = clear_lower_[1], l2 = clear_lower_[2];
  const double u0 = clear_upper_[0], u1 = clear_upper_[1], u2 = clear_upper_[2];
  std::size_t count = 0;
#pragma omp parallel for schedule(static) reduction(+ : count)
  for (std::size_t i = 0; i < n; ++i) {
    const double* xi = x + dim * i;
    // The common case first: clear of every walled face, and no lines to look at.
    const bool clear = xi[0] >= l0 && xi[0] <= u0 && xi[1] >= l1 && xi[1] <= u1 &&
                       (dim < 3 || (xi[2] >= l2 && xi[2] <= u2));
    if ((clear && !lines) || kind[i] != Kind::fluid) continue;
    if (guard(x + dim * i, v + dim * i)) ++count;
  }
  return count;
}

}  // namespace geohazard::sph
