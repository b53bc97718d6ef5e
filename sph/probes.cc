#include "sph/probes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "core/machine.h"
#include "core/parameters.h"
#include "sph/kernels.h"

namespace geohazard::sph {

namespace {
const char* const section = "probes";
const char* const axis_names[3] = {"x", "y", "z"};
const char* const face_names[6] = {"left", "right", "front", "back", "bottom", "top"};

const char* face_name(int face, int dim) {
  // Faces are stored as -x, +x, -y, +y, -z, +z; the last axis is vertical.
  if (face / 2 == dim - 1) return face % 2 ? "top" : "bottom";
  return face_names[face];
}

template <class K>
void shepard(const K& kernel, const double* xp, const ParticleSet& ps, const CellGrid& grid,
             const std::vector<Field>& fields, std::vector<double>& out) {
  constexpr int D = K::dimension;
  const double* x = ps.data(Field::position);
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  const std::int32_t* kind = ps.kind();
  const double support2 = kernel.support() * kernel.support();
  double sum_w = 0;
  std::fill(out.begin(), out.end(), 0.0);
  grid.for_each_range_at(xp, [&](std::uint32_t b, std::uint32_t e) {
    for (std::uint32_t j = b; j < e; ++j) {
      if (kind[j] != Kind::fluid) continue;
      double r2 = 0;
      for (int d = 0; d < D; ++d) r2 += (xp[d] - x[D * j + d]) * (xp[d] - x[D * j + d]);
      if (r2 >= support2) continue;
      const double wv = kernel.w(std::sqrt(r2)) * m[j] / rho[j];
      sum_w += wv;
      std::size_t k = 0;
      for (Field f : fields) {
        const int nc = ps.components(f);
        for (int c = 0; c < nc; ++c) out[k++] += wv * ps.data(f)[nc * j + c];
      }
    }
  });
  // Away from the fluid (sum of weights below a tenth of full support) the probe reads NaN.
  if (sum_w < 0.1)
    std::fill(out.begin(), out.end(), std::nan(""));
  else
    for (auto& o : out) o /= sum_w;
}

template <class K>
void wall_forces(const K& kernel, const ParticleSet& ps, const CellGrid& grid,
                 const TankGeometry& g, std::vector<double>& force) {
  constexpr int D = K::dimension;
  const std::size_t n = ps.n_active();
  const double* x = ps.data(Field::position);
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  const double* p = ps.data(Field::pressure);
  const std::int32_t* kind = ps.kind();
  const double support2 = kernel.support() * kernel.support();
  std::fill(force.begin(), force.end(), 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::wall) continue;
    // The face of a wall particle: the first axis along which it lies outside the tank.
    int face = -1;
    for (int d = 0; d < D && face < 0; ++d) {
      if (x[D * i + d] < g.tank.lower[d]) face = 2 * d;
      else if (x[D * i + d] > g.tank.upper[d]) face = 2 * d + 1;
    }
    if (face < 0) continue;
    double f[3] = {0, 0, 0};
    grid.for_each_range(i, [&](std::uint32_t b, std::uint32_t e) {
      for (std::uint32_t j = b; j < e; ++j) {
        if (kind[j] != Kind::fluid) continue;
        double dx[3] = {0, 0, 0}, r2 = 0;
        for (int d = 0; d < D; ++d) {
          dx[d] = x[D * j + d] - x[D * i + d];
          r2 += dx[d] * dx[d];
        }
        if (r2 >= support2) continue;
        // Reaction of the pressure term of the fluid momentum equation.
        const double s = m[i] * m[j] * (p[i] + p[j]) / (rho[i] * rho[j]) *
                         kernel.gradient_factor(std::sqrt(r2));
        for (int d = 0; d < D; ++d) f[d] += s * dx[d];
      }
    });
    for (int d = 0; d < D; ++d) force[3 * face + d] += f[d];
  }
}

}  // namespace

void Probes::declare_parameters(core::ParameterSchema& s) {
  s.add_text(section, "body", "",
             "the body the probes sample (a module of sph.modules); empty: the first");
  s.add_tuples(section, "points", "", 0, "m", "probe points, ';'-separated x,y (2D) or x,y,z (3D)");
  s.add_tuples(section, "lines", "", 0, "m",
               "probe lines, ';'-separated x0,y0,x1,y1,n (2D) or x0,y0,z0,x1,y1,z1,n (3D): n "
               "samples from the first point to the second");
  s.add_tuples(section, "volumes", "", 0, "m",
               "control volumes, ';'-separated boxes x0,y0,x1,y1 (2D) or x0,y0,z0,x1,y1,z1");
  s.add_tuples(section, "gauges", "", 0, "m",
               "surface level gauges, ';'-separated horizontal positions x (2D) or x,y (3D): the "
               "free-surface elevation above each, written to gauges.csv");
  s.add_multiple_selection(section, "fields", "pressure,velocity",
                           "pressure|velocity|density", "fields sampled at points and lines");
  s.add_bool(section, "wall_forces", true, "write the fluid force on each walled tank face");
  s.add_real(section, "interval", 0.01, 0, 1e9, "s", "simulated time between probe samples");
}

Probes::Probes(const core::Parameters& prm, const Environment& env, const TankGeometry& geometry,
               const ParticleSet& particles)
    : env_(env), interval_(prm.real("probes.interval")) {
  const std::string& file = prm.source_file();
  const int dim = env.dim;
  for (const auto& f : prm.list("probes.fields")) {
    const Field field = field_by_name(f);
    if (!particles.has(field))
      throw core::InputError(file, "probes.fields",
                             "field '" + f + "' is not carried by this scene's modules");
    fields_.push_back(field);
  }
  for (const auto& t : prm.tuples("probes.points")) {
    if (static_cast<int>(t.size()) != dim)
      throw core::InputError(file, "probes.points",
                             "a point needs " + std::to_string(dim) + " coordinates");
    std::array<double, 3> p{};
    for (int d = 0; d < dim; ++d) p[d] = t[d];
    points_.push_back(p);
  }
  for (const auto& t : prm.tuples("probes.lines")) {
    if (static_cast<int>(t.size()) != 2 * dim + 1)
      throw core::InputError(file, "probes.lines",
                             "a line needs " + std::to_string(2 * dim + 1) + " numbers");
    Line l{};
    for (int d = 0; d < dim; ++d) {
      l.a[d] = t[d];
      l.b[d] = t[dim + d];
    }
    const double n = t[2 * dim];
    if (!(n >= 2 && n <= 1e9) || n != std::floor(n)) {
      std::ostringstream m;
      m << "the sample count n must be an integer from 2 to 1e9, not " << n;
      throw core::InputError(file, "probes.lines", m.str());
    }
    l.n = static_cast<int>(n);
    lines_.push_back(l);
  }
  check_memory(prm);
  for (const auto& t : prm.tuples("probes.volumes")) {
    if (static_cast<int>(t.size()) != 2 * dim)
      throw core::InputError(file, "probes.volumes",
                             "a box needs " + std::to_string(2 * dim) + " numbers");
    Box b;
    for (int d = 0; d < dim; ++d) {
      b.lower[d] = t[d];
      b.upper[d] = t[dim + d];
      if (!(b.upper[d] > b.lower[d]))
        throw core::InputError(file, "probes.volumes", "upper corner must lie above lower corner");
    }
    volumes_.push_back(b);
  }
  for (const auto& t : prm.tuples("probes.gauges")) {
    if (static_cast<int>(t.size()) != dim - 1)
      throw core::InputError(file, "probes.gauges",
                             "a gauge needs " + std::to_string(dim - 1) + " horizontal coordinate" +
                                 (dim == 3 ? "s" : ""));
    std::array<double, 2> g{};
    for (int d = 0; d + 1 < dim; ++d) {
      g[d] = t[d];
      if (g[d] < geometry.tank.lower[d] || g[d] > geometry.tank.upper[d])
        throw core::InputError(file, "probes.gauges", "gauge position lies outside the tank");
    }
    gauges_.push_back(g);
  }
  if (prm.boolean("probes.wall_forces"))
    for (int f = 0; f < 2 * dim; ++f)
      if (geometry.walled[f]) wall_faces_.push_back(f);
  geometry_ = geometry;
}

void Probes::check_memory(const core::Parameters& prm) const {
  // The series are kept in memory until they are written (core/time_series.h): a row of every
  // line's samples per interval, each sample its position and the fields' components. Refused
  // before anything is allocated when that cannot fit (an interval of 0 samples every step and
  // is counted as one row, a floor).
  const int dim = env_.dim;
  double values = 2 + dim;
  for (Field f : fields_) values += field_info(f).components == 0 ? dim : field_info(f).components;
  double samples = 0;
  for (const Line& l : lines_) samples += l.n;
  const double rows = interval_ > 0 ? std::floor(prm.real("sph.end_time") / interval_) + 1 : 1;
  const double bytes = 8 * values * samples * rows;
  const double memory = core::physical_memory_bytes();
  if (bytes <= memory) return;
  std::ostringstream m;
  m.precision(3);
  m << "the probe lines' " << samples << " samples over " << rows << " sampling times would "
    << "hold " << bytes / 1e9 << " GB in memory, more than this machine's " << memory / 1e9
    << " GB: fewer samples or a longer probes.interval";
  throw core::InputError(prm.source_file(), "probes.lines", m.str());
}

bool Probes::empty() const {
  return points_.empty() && lines_.empty() && volumes_.empty() && gauges_.empty() &&
         wall_faces_.empty();
}

void Probes::open(const std::string& dir) {
  const int dim = env_.dim;
  auto field_columns = [&](const std::string& prefix) {
    std::vector<std::string> c;
    for (Field f : fields_) {
      const int nc = field_info(f).components == 0 ? dim : field_info(f).components;
      for (int k = 0; k < nc; ++k)
        c.push_back(prefix + field_info(f).name + (nc > 1 ? std::string("_") + axis_names[k] : "") +
                    " [" + field_info(f).unit + "]");
    }
    return c;
  };
  if (!points_.empty()) {
    std::vector<std::string> c{"time [s]"};
    for (std::size_t p = 0; p < points_.size(); ++p)
      for (auto& s : field_columns("p" + std::to_string(p) + " ")) c.push_back(s);
    point_series_ = core::TimeSeries(dir + "/probes_points.csv", c);
  }
  line_series_.clear();
  for (std::size_t l = 0; l < lines_.size(); ++l) {
    std::vector<std::string> c{"time [s]", "sample"};
    for (int d = 0; d < dim; ++d) c.push_back(std::string(axis_names[d]) + " [m]");
    for (auto& s : field_columns("")) c.push_back(s);
    line_series_.emplace_back(dir + "/probes_line" + std::to_string(l) + ".csv", c);
  }
  if (!volumes_.empty()) {
    std::vector<std::string> c{"time [s]"};
    const std::string per = dim == 2 ? "/m" : "";
    for (std::size_t v = 0; v < volumes_.size(); ++v) {
      const std::string p = "v" + std::to_string(v) + " ";
      c.push_back(p + "mass [kg" + per + "]");
      c.push_back(p + "kinetic energy [J" + per + "]");
      c.push_back(p + "particles");
      for (int d = 0; d < dim; ++d) c.push_back(p + "mean velocity_" + axis_names[d] + " [m/s]");
    }
    volume_series_ = core::TimeSeries(dir + "/probes_volumes.csv", c);
  }
  if (!gauges_.empty()) {
    std::vector<std::string> c{"time [s]"};
    for (std::size_t g = 0; g < gauges_.size(); ++g)
      c.push_back("g" + std::to_string(g) + " surface level [m]");
    gauge_series_ = core::TimeSeries(dir + "/gauges.csv", c);
  }
  if (!wall_faces_.empty()) {
    std::vector<std::string> c{"time [s]"};
    for (int f : wall_faces_)
      for (int d = 0; d < dim; ++d)
        c.push_back(std::string(face_name(f, dim)) + " force_" + axis_names[d] +
                    (dim == 2 ? " [N/m]" : " [N]"));
    wall_series_ = core::TimeSeries(dir + "/walls.csv", c);
  }
}

void Probes::resume(double time) {
  for (auto* s : {&point_series_, &volume_series_, &gauge_series_, &wall_series_})
    if (s->active()) s->resume(time);
  for (auto& s : line_series_) s.resume(time);
}

std::vector<double> Probes::interpolate(const double* x, const ParticleSet& ps,
                                        const CellGrid& grid) const {
  std::size_t n = 0;
  for (Field f : fields_) n += ps.components(f);
  std::vector<double> out(n, 0.0);
  with_kernel(env_, [&](const auto& k) { shepard(k, x, ps, grid, fields_, out); });
  return out;
}

void Probes::sample(double time, const ParticleSet& ps, const CellGrid& grid) {
  const int dim = env_.dim;
  if (!points_.empty()) {
    std::vector<double> row{time};
    for (const auto& p : points_)
      for (double v : interpolate(p.data(), ps, grid)) row.push_back(v);
    point_series_.add_row(row);
  }
  for (std::size_t l = 0; l < lines_.size(); ++l) {
    const Line& line = lines_[l];
    for (int s = 0; s < line.n; ++s) {
      const double f = double(s) / (line.n - 1);
      double x[3] = {0, 0, 0};
      for (int d = 0; d < dim; ++d) x[d] = line.a[d] + f * (line.b[d] - line.a[d]);
      std::vector<double> row{time, double(s)};
      for (int d = 0; d < dim; ++d) row.push_back(x[d]);
      for (double v : interpolate(x, ps, grid)) row.push_back(v);
      line_series_[l].add_row(row);
    }
  }
  if (!volumes_.empty()) {
    std::vector<double> row{time};
    const double* x = ps.data(Field::position);
    const double* v = ps.data(Field::velocity);
    const double* m = ps.data(Field::mass);
    for (const auto& b : volumes_) {
      double mass = 0, ke = 0, count = 0, mv[3] = {0, 0, 0};
      for (std::size_t i = 0; i < ps.n_active(); ++i) {
        if (ps.kind()[i] != Kind::fluid) continue;
        bool inside = true;
        for (int d = 0; d < dim; ++d)
          inside = inside && x[dim * i + d] >= b.lower[d] && x[dim * i + d] < b.upper[d];
        if (!inside) continue;
        double v2 = 0;
        for (int d = 0; d < dim; ++d) {
          v2 += v[dim * i + d] * v[dim * i + d];
          mv[d] += m[i] * v[dim * i + d];
        }
        mass += m[i];
        ke += 0.5 * m[i] * v2;
        count += 1;
      }
      row.push_back(mass);
      row.push_back(ke);
      row.push_back(count);
      for (int d = 0; d < dim; ++d) row.push_back(mass > 0 ? mv[d] / mass : 0.0);
    }
    volume_series_.add_row(row);
  }
  if (!gauges_.empty()) {
    std::vector<double> row{time};
    for (const auto& g : gauges_) row.push_back(surface_level(g.data(), ps));
    gauge_series_.add_row(row);
  }
  if (!wall_faces_.empty()) {
    std::vector<double> force(18, 0.0);
    with_kernel(env_, [&](const auto& k) { wall_forces(k, ps, grid, geometry_, force); });
    std::vector<double> row{time};
    for (int f : wall_faces_)
      for (int d = 0; d < dim; ++d) row.push_back(force[3 * f + d]);
    wall_series_.add_row(row);
  }
}

double Probes::surface_level(const double* xh, const ParticleSet& ps) const {
  const int dim = env_.dim;
  const double* x = ps.data(Field::position);
  const double half = 0.5 * env_.dp;
  double top = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != Kind::fluid) continue;
    double r2 = 0;
    for (int d = 0; d + 1 < dim; ++d) r2 += (x[dim * i + d] - xh[d]) * (x[dim * i + d] - xh[d]);
    if (r2 <= half * half) top = std::max(top, x[dim * i + dim - 1]);
  }
  return std::isfinite(top) ? top + half : std::nan("");
}

void Probes::flush() const {
  for (const auto* s : {&point_series_, &volume_series_, &gauge_series_, &wall_series_})
    if (s->active()) s->flush();
  for (const auto& s : line_series_) s.flush();
}

}  // namespace geohazard::sph
