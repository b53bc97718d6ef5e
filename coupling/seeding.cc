#include "coupling/seeding.h"

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>

namespace geohazard::coupling {

namespace {
const double* corner(const fem_init::FemState& s, std::size_t cell, int k) {
  return s.vertices.data() + 8 * cell + 2 * (k % 4);
}

/// Is (x, y) inside the counter-clockwise quadrilateral, its edges included (a relative
/// tolerance of 1e-12 of the edge length squared)?
bool inside_cell(const fem_init::FemState& s, std::size_t cell, double x, double y) {
  for (int k = 0; k < 4; ++k) {
    const double* a = corner(s, cell, k);
    const double* b = corner(s, cell, k + 1);
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    const double cross = ex * (y - a[1]) - ey * (x - a[0]);
    if (cross < -1e-12 * (ex * ex + ey * ey)) return false;
  }
  return true;
}

/// Linear least-squares fits a + b (x - x_c) + c (y - y_c) of the fields of one cell through its
/// quadrature points.
struct CellFit {
  double xc = 0, yc = 0;
  std::vector<double> coefficients;  ///< 3 per field component

  CellFit(const fem_init::FemState& s, std::size_t cell,
          const std::vector<std::pair<const std::vector<double>*, int>>& fields) {
    const std::size_t m = s.points_per_cell;
    const double* xy = s.xy.data() + 2 * m * cell;
    for (std::size_t q = 0; q < m; ++q) {
      xc += xy[2 * q] / double(m);
      yc += xy[2 * q + 1] / double(m);
    }
    Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
    for (std::size_t q = 0; q < m; ++q) {
      const Eigen::Vector3d p(1, xy[2 * q] - xc, xy[2 * q + 1] - yc);
      normal += p * p.transpose();
    }
    const auto solver = normal.ldlt();
    for (const auto& [values, components] : fields)
      for (int c = 0; c < components; ++c) {
        Eigen::Vector3d rhs = Eigen::Vector3d::Zero();
        for (std::size_t q = 0; q < m; ++q) {
          const Eigen::Vector3d p(1, xy[2 * q] - xc, xy[2 * q + 1] - yc);
          rhs += p * (*values)[(m * cell + q) * components + c];
        }
        const Eigen::Vector3d a = solver.solve(rhs);
        coefficients.insert(coefficients.end(), {a[0], a[1], a[2]});
      }
  }
  double value(std::size_t k, double x, double y) const {
    return coefficients[3 * k] + coefficients[3 * k + 1] * (x - xc) +
           coefficients[3 * k + 2] * (y - yc);
  }
};
}  // namespace

CellLocator::CellLocator(const fem_init::FemState& state) : state_(state) {
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300}, area = 0;
  for (std::size_t c = 0; c < state.n_cells; ++c)
    for (int k = 0; k < 4; ++k)
      for (int d = 0; d < 2; ++d) {
        lo[d] = std::min(lo[d], corner(state, c, k)[d]);
        hi[d] = std::max(hi[d], corner(state, c, k)[d]);
      }
  for (double w : state.weight) area += w;
  // Bins about the size of a cell.
  const double h = std::sqrt(std::max(area, 1e-300) / double(std::max<std::size_t>(state.n_cells, 1)));
  for (int d = 0; d < 2; ++d) {
    lower_[d] = lo[d];
    n_[d] = std::max<long>(1, static_cast<long>(std::ceil((hi[d] - lo[d]) / h)));
    size_[d] = std::max(hi[d] - lo[d], 1e-300) / double(n_[d]);
  }
  std::vector<std::vector<std::uint32_t>> bins(static_cast<std::size_t>(n_[0] * n_[1]));
  auto bin_of = [&](double v, int d) {
    return std::clamp(static_cast<long>(std::floor((v - lower_[d]) / size_[d])), 0L, n_[d] - 1);
  };
  for (std::size_t c = 0; c < state.n_cells; ++c) {
    double clo[2] = {1e300, 1e300}, chi[2] = {-1e300, -1e300};
    for (int k = 0; k < 4; ++k)
      for (int d = 0; d < 2; ++d) {
        clo[d] = std::min(clo[d], corner(state, c, k)[d]);
        chi[d] = std::max(chi[d], corner(state, c, k)[d]);
      }
    for (long j = bin_of(clo[1], 1); j <= bin_of(chi[1], 1); ++j)
      for (long i = bin_of(clo[0], 0); i <= bin_of(chi[0], 0); ++i)
        bins[static_cast<std::size_t>(j * n_[0] + i)].push_back(static_cast<std::uint32_t>(c));
  }
  start_.push_back(0);
  for (const auto& b : bins) {
    cells_.insert(cells_.end(), b.begin(), b.end());
    start_.push_back(static_cast<std::uint32_t>(cells_.size()));
  }
}

long CellLocator::find(double x, double y) const {
  const long i = static_cast<long>(std::floor((x - lower_[0]) / size_[0]));
  const long j = static_cast<long>(std::floor((y - lower_[1]) / size_[1]));
  // A point on the upper edge of the box falls just past the last bin.
  long best = -1;
  for (long jj = std::max(j - 1, 0L); jj <= std::min(j, n_[1] - 1); ++jj)
    for (long ii = std::max(i - 1, 0L); ii <= std::min(i, n_[0] - 1); ++ii) {
      const std::size_t b = static_cast<std::size_t>(jj * n_[0] + ii);
      for (std::uint32_t k = start_[b]; k < start_[b + 1]; ++k) {
        const long c = cells_[k];
        if ((best < 0 || c < best) && inside_cell(state_, static_cast<std::size_t>(c), x, y))
          best = c;
      }
    }
  return best;
}

std::vector<std::vector<double>> ground_lines(const fem_init::FemState& s,
                                              const std::vector<int>& rigid_ids) {
  using Point = std::pair<double, double>;
  auto rigid = [&](std::size_t c) {
    return std::find(rigid_ids.begin(), rigid_ids.end(), s.material_id[c]) != rigid_ids.end();
  };
  // Every cell edge a -> b (counter-clockwise in its cell), keyed by its end points: an edge
  // shared by two cells appears once in each direction.
  std::map<std::pair<Point, Point>, std::size_t> edges;
  for (std::size_t c = 0; c < s.n_cells; ++c)
    for (int k = 0; k < 4; ++k) {
      const double* a = corner(s, c, k);
      const double* b = corner(s, c, k + 1);
      edges[{{a[0], a[1]}, {b[0], b[1]}}] = c;
    }
  // Ground segments, run with the rigid cell on the right: the reverse of the rigid cell's own
  // counter-clockwise edge.
  std::map<Point, Point> next;
  for (const auto& [edge, c] : edges) {
    if (!rigid(c)) continue;
    const auto twin = edges.find({edge.second, edge.first});
    bool ground = false;
    if (twin != edges.end()) {
      ground = !rigid(twin->second);
    } else {
      // Outer boundary: the outward normal of a -> b (counter-clockwise) is (dy, -dx) / |ab|.
      const double dx = edge.second.first - edge.first.first, dy = edge.second.second - edge.first.second;
      ground = -dx > 1e-3 * std::hypot(dx, dy);
    }
    if (ground) next[edge.second] = edge.first;
  }
  // Chain the segments into polylines, starting at points no segment ends at.
  std::map<Point, int> ends;
  for (const auto& [from, to] : next) ends[to] += 1;
  std::vector<std::vector<double>> lines;
  auto follow = [&](Point p) {
    std::vector<double> line = {p.first, p.second};
    for (auto it = next.find(p); it != next.end(); it = next.find(p)) {
      p = it->second;
      next.erase(it);
      line.insert(line.end(), {p.first, p.second});
    }
    lines.push_back(std::move(line));
  };
  std::vector<Point> starts;
  for (const auto& [from, to] : next)
    if (!ends.count(from)) starts.push_back(from);
  for (const Point& p : starts) follow(p);
  while (!next.empty()) follow(next.begin()->first);  // closed loops
  return lines;
}

SeededParticles seed_particles(const fem_init::FemState& s, const SeedOptions& o) {
  SeededParticles out;
  const CellLocator locator(s);
  // The lattice over the bounding box of the moving cells.
  double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
  for (std::size_t c = 0; c < s.n_cells; ++c) {
    if (!o.moving.count(s.material_id[c])) continue;
    for (std::size_t q = 0; q < s.points_per_cell; ++q)
      out.fem_mass[s.material_id[c]] += o.density.at(s.material_id[c]) * s.weight[s.points_per_cell * c + q];
    for (int k = 0; k < 4; ++k)
      for (int d = 0; d < 2; ++d) {
        lo[d] = std::min(lo[d], corner(s, c, k)[d]);
        hi[d] = std::max(hi[d], corner(s, c, k)[d]);
      }
  }
  if (out.fem_mass.empty()) return out;
  const bool with_pore = s.pore_pressure.size() == s.n_cells * s.points_per_cell;
  std::vector<std::pair<const std::vector<double>*, int>> fields = {{&s.stress_eff, 4}};
  if (with_pore) fields.emplace_back(&s.pore_pressure, 1);
  const bool with_trigger = s.pore_pressure_trigger.size() == s.n_cells * s.points_per_cell;
  const int trigger_index = 4 + (with_pore ? 1 : 0);
  if (with_trigger) fields.emplace_back(&s.pore_pressure_trigger, 1);
  const bool with_plastic = s.plastic_strain.size() == s.n_cells * s.points_per_cell;
  std::map<long, CellFit> fits;  // built for the cells that hold a particle
  long i0[2], i1[2];
  for (int d = 0; d < 2; ++d) {
    i0[d] = static_cast<long>(std::floor((lo[d] - o.origin[d]) / o.dp - 0.5));
    i1[d] = static_cast<long>(std::ceil((hi[d] - o.origin[d]) / o.dp - 0.5));
  }
  for (long j = i0[1]; j <= i1[1]; ++j)
    for (long i = i0[0]; i <= i1[0]; ++i) {
      const double x = o.origin[0] + (i + 0.5) * o.dp, y = o.origin[1] + (j + 0.5) * o.dp;
      const long c = locator.find(x, y);
      if (c < 0) continue;
      const int id = s.material_id[c];
      const auto moving = o.moving.find(id);
      if (moving == o.moving.end()) continue;
      auto fit = fits.find(c);
      if (fit == fits.end()) fit = fits.emplace(c, CellFit(s, static_cast<std::size_t>(c), fields)).first;
      out.position.insert(out.position.end(), {x, y});
      out.material.push_back(moving->second);
      out.fem_material.push_back(id);
      const CellFit& f = fit->second;
      out.stress.insert(out.stress.end(),
                        {f.value(0, x, y), f.value(1, x, y), f.value(2, x, y), f.value(3, x, y), 0.0, 0.0});
      if (with_pore) out.pore_pressure.push_back(f.value(4, x, y));
      if (with_trigger) out.pore_pressure_trigger.push_back(f.value(trigger_index, x, y));
      if (with_plastic) {
        // The cell's mean: the zone of plastic cells stays sharp, and a fit of a field that is
        // zero at most points cannot turn negative.
        double sum = 0, area = 0;
        for (std::size_t q = 0; q < s.points_per_cell; ++q) {
          const std::size_t k = s.points_per_cell * static_cast<std::size_t>(c) + q;
          sum += s.plastic_strain[k] * s.weight[k];
          area += s.weight[k];
        }
        out.plastic_strain.push_back(area > 0 ? sum / area : 0.0);
      }
    }
  // Each material's FEM mass shared by its particles.
  std::map<int, std::size_t> count;
  for (int id : out.fem_material) ++count[id];
  out.mass.resize(out.size());
  for (std::size_t p = 0; p < out.size(); ++p)
    out.mass[p] = out.fem_mass.at(out.fem_material[p]) / double(count.at(out.fem_material[p]));
  return out;
}

}  // namespace geohazard::coupling
