#include "sph/geometry.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "core/error.h"
#include "core/hdf5_file.h"
#include "core/log.h"
#include "core/parameters.h"

namespace geohazard::sph {

namespace {
const char* const section = "geometry";

Box to_box(const std::vector<double>& t, int dim, const std::string& file, const std::string& key) {
  if (static_cast<int>(t.size()) != 2 * dim) {
    std::ostringstream m;
    m << "a box needs " << 2 * dim << " numbers (lower corner, then upper corner) in " << dim
      << "D, got " << t.size();
    throw core::InputError(file, key, m.str());
  }
  Box b;
  for (int d = 0; d < dim; ++d) {
    b.lower[d] = t[d];
    b.upper[d] = t[dim + d];
    if (!(b.upper[d] > b.lower[d]))
      throw core::InputError(file, key, "box upper corner must lie above its lower corner in "
                                        "every direction");
  }
  return b;
}
}  // namespace

namespace {
/// Is x behind a walled tank face, where the tank's own wall particles stand?
bool behind_walled_face(const TankGeometry& g, const double* x) {
  bool behind = false;
  for (int d = 0; d < g.dim; ++d) {
    behind |= g.walled[2 * d] && x[d] < g.tank.lower[d];
    behind |= g.walled[2 * d + 1] && x[d] > g.tank.upper[d];
  }
  return behind;
}

/// True when x, whose closest point of the line is c, lies past an open end of it (along the
/// end segment's direction, by more than a rounding of dp): the wall ends with its line.
bool beyond_open_end(const Polyline& line, const ClosestPoint& c, const Point2& x, double dp) {
  const long last = static_cast<long>(line.points.size()) - 1;
  if (line.closed || !c.at_vertex || (c.vertex != 0 && c.vertex != last)) return false;
  const Point2& end = line.points[c.vertex];
  const Point2& before = line.points[c.vertex == 0 ? 1 : last - 1];
  const double t[2] = {end[0] - before[0], end[1] - before[1]};
  const double along = (x[0] - end[0]) * t[0] + (x[1] - end[1]) * t[1];
  return along > 1e-9 * dp * std::hypot(t[0], t[1]);
}

/// The wall particles of the wall lines on the particle lattice: every lattice point (inside the
/// tank, or past an open face) that lies behind a line within wall_layers spacings of it, and
/// not past an open end of it. (The band behind the end's normal used to run on past the end
/// by up to wall_layers spacings: at the toe of Charny's dam it stood beside the foot of the
/// seepage face, and its ghosts doubled the toe's drained conductance.)
void lattice_line_walls(TankGeometry& g, double dp) {
  const double band = g.wall_layers * dp;
  std::set<std::pair<long, long>> taken;
  for (std::size_t k = 0; k < g.wall_lines.size(); ++k) {
    const Polyline& line = g.wall_lines[k];
    long lo[2], hi[2];
    for (int d = 0; d < 2; ++d) {
      double a = 1e300, b = -1e300;
      for (const auto& p : line.points) {
        a = std::min(a, p[d]);
        b = std::max(b, p[d]);
      }
      lo[d] = static_cast<long>(std::floor((a - band - g.tank.lower[d]) / dp)) - 1;
      hi[d] = static_cast<long>(std::ceil((b + band - g.tank.lower[d]) / dp)) + 1;
    }
    for (long j = lo[1]; j <= hi[1]; ++j)
      for (long i = lo[0]; i <= hi[0]; ++i) {
        const double x[3] = {g.tank.lower[0] + (i + 0.5) * dp, g.tank.lower[1] + (j + 0.5) * dp, 0};
        if (behind_walled_face(g, x) || taken.count({i, j})) continue;
        const ClosestPoint c = closest_point(line, {x[0], x[1]});
        const double s = c.signed_distance;
        if (s >= 0 || s < -band || beyond_open_end(line, c, {x[0], x[1]}, dp)) continue;
        taken.emplace(i, j);
        g.line_walls.push_back({{x[0], x[1], 0.0}, static_cast<int>(k)});
      }
  }
}

/// Reads geometry.wall_lines and geometry.fluid_polygons and generates the wall particles of the
/// wall lines, so that a line too sharp for its wall band is an input error before any output.
void read_polylines(const core::Parameters& prm, TankGeometry& g, double dp) {
  const std::string& file = prm.source_file();
  const bool layered = prm.text("geometry.wall_line_particles") == "layers";
  g.line_clearance = layered ? 0.5 * dp : 0.0;
  for (const char* key : {"geometry.wall_lines", "geometry.fluid_polygons"}) {
    const bool walls = std::string(key) == "geometry.wall_lines";
    const auto tuples = prm.tuples(key);
    if (!tuples.empty() && g.dim != 2)
      throw core::InputError(file, key, "polylines exist only in 2D scenes");
    for (std::size_t k = 0; k < tuples.size(); ++k) {
      const std::string which = "polyline " + std::to_string(k + 1) + ": ";
      Polyline line;
      try {
        line = make_polyline(tuples[k]);
      } catch (const std::invalid_argument& e) {
        throw core::InputError(file, key, which + e.what());
      }
      if (!walls) {
        if (!line.closed)
          throw core::InputError(file, key, which + "a fluid polygon must be closed (repeat its "
                                                    "first point at the end)");
        for (const auto& p : line.points)
          for (int d = 0; d < 2; ++d)
            if (p[d] < g.tank.lower[d] - 1e-12 || p[d] > g.tank.upper[d] + 1e-12)
              throw core::InputError(file, key, which + "the polygon lies outside the tank");
        g.fluid_polygons.push_back(std::move(line));
        continue;
      }
      if (layered) {
        std::vector<Point2> particles;
        try {
          particles = wall_particles(line, dp, g.wall_layers);
        } catch (const std::invalid_argument& e) {
          throw core::InputError(file, key, which + e.what());
        }
        for (const auto& p : particles) {
          const double x[3] = {p[0], p[1], 0.0};
          if (!behind_walled_face(g, x)) g.line_walls.push_back({{p[0], p[1], 0.0}, int(k)});
        }
      }
      g.wall_lines.push_back(std::move(line));
    }
  }
  if (!layered) lattice_line_walls(g, dp);
}

/// Reads and checks geometry.particle_file: positions inside the tank, finite values, datasets of
/// matching sizes; throws InputError naming the file and the dataset.
void read_particle_file(const core::Parameters& prm, TankGeometry& g) {
  const std::string path = prm.text("geometry.particle_file");
  if (path.empty()) return;
  auto& f = g.file;
  f.path = path;
  const core::Hdf5Reader in(path);
  if (!in.has("position"))
    throw core::InputError(path, "position", "dataset 'position' (" + std::to_string(g.dim) +
                                                 " values per particle [m]) not found");
  f.x = in.read_real("position");
  if (f.x.empty() || f.x.size() % g.dim != 0)
    throw core::InputError(path, "position", "holds " + std::to_string(f.x.size()) +
                                                 " values, not a positive multiple of the "
                                                 "dimension " + std::to_string(g.dim));
  const std::size_t n = f.x.size() / g.dim;
  auto check = [&](const char* name, const std::vector<double>& v, std::size_t per) {
    if (v.size() != per * n) {
      std::ostringstream m;
      m << "holds " << v.size() << " values; " << n << " particles need " << per * n;
      throw core::InputError(path, name, m.str());
    }
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!std::isfinite(v[k])) {
        std::ostringstream m;
        m << "value " << k << " (particle " << k / per << ") is not finite";
        throw core::InputError(path, name, m.str());
      }
  };
  check("position", f.x, g.dim);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < g.dim; ++d)
      if (f.x[g.dim * i + d] <= g.tank.lower[d] || f.x[g.dim * i + d] >= g.tank.upper[d]) {
        std::ostringstream m;
        m << "particle " << i << " lies outside the tank (geometry.tank)";
        throw core::InputError(path, "position", m.str());
      }
  f.material.assign(n, 0);
  if (in.has("material")) {
    f.material = in.read_int("material");
    if (f.material.size() != n)
      throw core::InputError(path, "material", "holds " + std::to_string(f.material.size()) +
                                                   " values for " + std::to_string(n) +
                                                   " particles");
    for (std::size_t i = 0; i < n; ++i)
      if (f.material[i] < 0)
        throw core::InputError(path, "material", "particle " + std::to_string(i) +
                                                     " has a negative material index");
  }
  if (in.has("velocity")) {
    f.velocity = in.read_real("velocity");
    check("velocity", f.velocity, g.dim);
  }
  if (in.has("pressure")) {
    f.pressure = in.read_real("pressure");
    check("pressure", f.pressure, 1);
  }
  if (in.has("mass")) {
    f.mass = in.read_real("mass");
    check("mass", f.mass, 1);
    for (std::size_t i = 0; i < n; ++i)
      if (!(f.mass[i] > 0))
        throw core::InputError(path, "mass", "particle " + std::to_string(i) +
                                                 " has a mass that is not positive");
  }
}

/// Throws InputError when two moving particles lie closer than dp/2: two sources overlap.
void check_overlap(const TankGeometry& g, const ParticleSet& ps, double dp,
                   const std::string& file) {
  const int dim = g.dim;
  const double* x = ps.data(Field::position);
  std::map<std::array<long, 3>, std::vector<std::size_t>> cells;
  auto cell_of = [&](std::size_t i) {
    std::array<long, 3> c{{0, 0, 0}};
    for (int d = 0; d < dim; ++d) c[d] = static_cast<long>(std::floor(x[dim * i + d] / dp));
    return c;
  };
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind()[i] == Kind::fluid) cells[cell_of(i)].push_back(i);
  for (const auto& [c, members] : cells)
    for (const std::size_t i : members)
      for (long dz = (dim == 3 ? -1 : 0); dz <= (dim == 3 ? 1 : 0); ++dz)
        for (long dy = -1; dy <= 1; ++dy)
          for (long dx = -1; dx <= 1; ++dx) {
            const auto it = cells.find({{c[0] + dx, c[1] + dy, c[2] + dz}});
            if (it == cells.end()) continue;
            for (const std::size_t j : it->second) {
              if (j <= i) continue;
              double r2 = 0;
              for (int d = 0; d < dim; ++d) {
                const double e = x[dim * i + d] - x[dim * j + d];
                r2 += e * e;
              }
              if (r2 >= 0.25 * dp * dp) continue;
              std::ostringstream m;
              m << "two particle sources overlap: particles at (";
              for (int d = 0; d < dim; ++d) m << (d ? ", " : "") << x[dim * i + d];
              m << ") and (";
              for (int d = 0; d < dim; ++d) m << (d ? ", " : "") << x[dim * j + d];
              m << ") are closer than dp/2 = " << 0.5 * dp << " m";
              throw core::InputError(file, g.file.path.empty() ? "geometry.fluid"
                                                               : "geometry.particle_file",
                                     m.str());
            }
          }
}

/// Is the lattice point x clear of the wall lines: on their fluid side, at least the clearance
/// away?
bool clear_of_wall_lines(const TankGeometry& g, const double* x) {
  for (const auto& line : g.wall_lines) {
    const double s = closest_point(line, {x[0], x[1]}).signed_distance;
    if (g.line_clearance > 0 ? s < g.line_clearance * (1 - 1e-9) : s < 0) return false;
  }
  return true;
}

/// Calls f(x) for each lattice point x = tank.lower + (i + 1/2) dp of the tank that is clear of
/// the wall lines, in lattice order (x fastest).
template <class F>
void for_each_lattice_point(const TankGeometry& g, double dp, F&& f) {
  const int dim = g.dim;
  std::array<long, 3> n{{1, 1, 1}};
  for (int d = 0; d < dim; ++d) n[d] = std::lround((g.tank.upper[d] - g.tank.lower[d]) / dp);
  for (long k = 0; k < (dim == 3 ? n[2] : 1); ++k)
    for (long j = 0; j < n[1]; ++j)
      for (long i = 0; i < n[0]; ++i) {
        const long idx[3] = {i, j, k};
        double x[3] = {0, 0, 0};
        for (int d = 0; d < dim; ++d) x[d] = g.tank.lower[d] + (idx[d] + 0.5) * dp;
        if (!g.wall_lines.empty() && !clear_of_wall_lines(g, x)) continue;
        f(static_cast<const double*>(x));
      }
}
}  // namespace

void declare_geometry_parameters(core::ParameterSchema& s) {
  s.add_tuples(section, "tank", "0,0,4,3", 0, "m",
               "inner faces of the tank walls: x0,y0,x1,y1 in 2D, x0,y0,z0,x1,y1,z1 in 3D");
  s.add_multiple_selection(section, "walls", "left,right,bottom",
                           "left|right|bottom|top|front|back",
                           "tank faces that carry fixed walls; bottom/top are normal to the vertical (last) axis, front/back to y in 3D");
  s.add_tuples(section, "fluid", "0,0,1,2", 0, "m",
               "fluid blocks, ';'-separated boxes with the same layout as tank");
  s.add_selection(section, "initial_pressure", "hydrostatic", "hydrostatic|zero",
                  "initial fluid pressure: rho g depth below the top of each block, or zero");
  s.add_integer(section, "wall_layers", 0, 0, 10,
                "dummy particle layers behind each wall; 0 takes ceil(kernel support / dp)");
  s.add_tuples(section, "wall_lines", "", 0, "m",
               "2D walls of any shape: ';'-separated polylines x0,z0,x1,z1,... (closed when the "
               "last point repeats the first), with wall_layers layers of wall particles on the "
               "right of the direction of travel: a ground line runs from left to right, a closed "
               "line run counterclockwise holds the fluid inside");
  s.add_selection(section, "wall_line_particles", "lattice", "lattice|layers",
                  "wall particles of the wall lines: lattice (the lattice points of the fluid "
                  "within wall_layers spacings behind the line, so that lattice-filled bodies "
                  "meet their walls at one spacing, as at the tank faces), or layers (offset "
                  "curves at (k + 1/2) dp behind the line, resampled at dp: a smooth surface, "
                  "with the fluid kept dp/2 clear of the line)");
  s.add_tuples(section, "fluid_polygons", "", 0, "m",
               "2D fluid regions beside the blocks: ';'-separated closed polygons "
               "x0,z0,x1,z1,...,x0,z0, filled on the lattice of the blocks; a lattice point on an "
               "edge shared by two polygons belongs to one of them");
  s.add_text(section, "fluid_materials", "",
             "material of each fluid block by name (sph.soil.materials), comma list in the order "
             "of geometry.fluid; empty: every block is of the first material");
  s.add_text(section, "polygon_materials", "",
             "material of each fluid polygon by name, comma list in the order of "
             "geometry.fluid_polygons; empty: the first material");
  s.add_text(section, "particle_file", "",
             "HDF5 file of moving particles beside the blocks and polygons (the coupling stage "
             "writes one): dataset position (dim values per particle [m]), and optionally "
             "material (integer index), velocity [m/s], pressure [Pa] (water: its density "
             "follows), mass [kg] (default rho_0 dp^dim) and stress (6 per particle, xx, yy, zz, "
             "xy, yz, xz [Pa], read by the soil with initial_stress = file) or concentration (c / "
             "c_0, read by the transport module)");
  s.add_real(section, "open_margin", 0.5, 0, 100, "-",
             "the domain extends past each open tank face by this fraction of the tank size "
             "there; particles leaving the domain are removed");
}

TankGeometry read_geometry(const core::Parameters& prm, int dim, double dp, double support) {
  const std::string& file = prm.source_file();
  TankGeometry g;
  g.dim = dim;
  g.source_file = file;
  const auto tank = prm.tuples("geometry.tank");
  if (tank.size() != 1) throw core::InputError(file, "geometry.tank", "exactly one box expected");
  g.tank = to_box(tank.front(), dim, file, "geometry.tank");
  for (int d = 0; d < dim; ++d) {
    const double n = (g.tank.upper[d] - g.tank.lower[d]) / dp;
    if (n < 1.0) {
      std::ostringstream m;
      m << "particle spacing dp = " << dp << " m is larger than the tank ("
        << g.tank.upper[d] - g.tank.lower[d] << " m in direction " << d << ")";
      throw core::InputError(file, "sph.dp", m.str());
    }
    if (std::abs(n - std::round(n)) > 1e-6 * n) {
      std::ostringstream m;
      m << "tank size " << g.tank.upper[d] - g.tank.lower[d] << " m in direction " << d
        << " is not a whole multiple of dp = " << dp << " m";
      throw core::InputError(file, "geometry.tank", m.str());
    }
  }
  // Faces by name: x is horizontal, the last axis is vertical, y is the depth axis in 3D.
  const int up = dim - 1;
  for (const auto& w : prm.list("geometry.walls")) {
    if ((w == "front" || w == "back") && dim == 2)
      throw core::InputError(file, "geometry.walls", "face '" + w + "' exists only in 3D");
    const int f = w == "left" ? 0 : w == "right" ? 1 : w == "front" ? 2 : w == "back" ? 3
                  : w == "bottom" ? 2 * up : 2 * up + 1;
    g.walled[f] = true;
  }
  const long layers = prm.integer("geometry.wall_layers");
  g.wall_layers = layers > 0 ? static_cast<int>(layers)
                             : static_cast<int>(std::ceil(support / dp - 1e-9));
  if (g.wall_layers * dp < support * (1 - 1e-9))
    core::Log::warning("geometry.wall_layers: " + std::to_string(g.wall_layers) +
                       " layers are thinner than the kernel support; wall particles near the "
                       "fluid have truncated kernels");
  read_polylines(prm, g, dp);
  read_particle_file(prm, g);
  for (const auto& t : prm.tuples("geometry.fluid")) {
    Box b = to_box(t, dim, file, "geometry.fluid");
    for (int d = 0; d < dim; ++d)
      if (b.lower[d] < g.tank.lower[d] - 1e-12 || b.upper[d] > g.tank.upper[d] + 1e-12)
        throw core::InputError(file, "geometry.fluid", "fluid block lies outside the tank");
    g.fluid.push_back(b);
  }
  g.fluid_material_names = prm.list("geometry.fluid_materials");
  g.polygon_material_names = prm.list("geometry.polygon_materials");
  auto check_count = [&](const std::vector<std::string>& names, std::size_t sources,
                         const char* key, const char* what) {
    if (!names.empty() && names.size() != sources) {
      std::ostringstream m;
      m << names.size() << " material names for " << sources << " " << what
        << "; give one per source, in order";
      throw core::InputError(file, key, m.str());
    }
  };
  check_count(g.fluid_material_names, g.fluid.size(), "geometry.fluid_materials", "fluid blocks");
  check_count(g.polygon_material_names, g.fluid_polygons.size(), "geometry.polygon_materials",
              "fluid polygons");
  if (g.fluid.empty() && g.fluid_polygons.empty() && g.file.path.empty())
    throw core::InputError(file, "geometry.fluid",
                           "the scene has no fluid block, polygon or particle file (empty "
                           "domain)");
  g.hydrostatic = prm.text("geometry.initial_pressure") == "hydrostatic";
  const double margin = prm.real("geometry.open_margin");
  for (int d = 0; d < dim; ++d) {
    const double size = g.tank.upper[d] - g.tank.lower[d];
    const double wall = g.wall_layers * dp;
    g.domain.lower[d] = g.tank.lower[d] - (g.walled[2 * d] ? wall : margin * size + wall);
    g.domain.upper[d] = g.tank.upper[d] + (g.walled[2 * d + 1] ? wall : margin * size + wall);
  }
  for (std::size_t k = 0; k < g.line_walls.size(); ++k)
    for (int d = 0; d < dim; ++d)
      if (!(g.line_walls[k].x[d] > g.domain.lower[d] && g.line_walls[k].x[d] < g.domain.upper[d])) {
        std::ostringstream m;
        m << "polyline " << g.line_walls[k].line + 1 << ": its wall layers reach outside the "
          << "domain (the tank plus geometry.open_margin past its open faces)";
        throw core::InputError(file, "geometry.wall_lines", m.str());
      }
  return g;
}

void assign_source_materials(TankGeometry& g, const std::vector<std::string>& names) {
  auto assign = [&](const std::vector<std::string>& given, std::size_t sources, const char* key) {
    std::vector<std::int32_t> out(sources, 0);
    for (std::size_t k = 0; k < given.size(); ++k) {
      const auto it = std::find(names.begin(), names.end(), given[k]);
      if (it == names.end()) {
        std::string known;
        for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
        throw core::InputError(g.source_file, key,
                               "unknown material '" + given[k] + "' (the module's materials: " +
                                   known + ")");
      }
      out[k] = static_cast<std::int32_t>(it - names.begin());
    }
    return out;
  };
  g.fluid_material = assign(g.fluid_material_names, g.fluid.size(), "geometry.fluid_materials");
  g.polygon_material =
      assign(g.polygon_material_names, g.fluid_polygons.size(), "geometry.polygon_materials");
}

double fill_particles(const TankGeometry& g, double dp, const std::vector<double>& densities,
                      double gravity, ParticleSet& ps) {
  const int dim = g.dim;
  const double volume = std::pow(dp, dim);
  const double rho0 = densities.at(0);
  const double mass = rho0 * volume;
  auto material_of = [](const std::vector<std::int32_t>& m, std::size_t k) {
    return k < m.size() ? m[k] : 0;
  };
  std::array<long, 3> n{{1, 1, 1}};
  for (int d = 0; d < dim; ++d) n[d] = std::lround((g.tank.upper[d] - g.tank.lower[d]) / dp);
  const long L = g.wall_layers;
  const bool with_pressure = ps.has(Field::pressure);
  double deepest = 0;

  // Fluid: lattice points inside a block or polygon and clear of the wall lines; a point inside
  // several blocks is made once. The hydrostatic depth is taken below the top of the block, or
  // of the polygon's highest vertex.
  const auto& file = g.file;
  for (std::size_t i = 0; i < file.size(); ++i) {
    const double* xi = file.x.data() + dim * i;
    const std::int32_t k = file.material[i];
    const double rho = static_cast<std::size_t>(k) < densities.size() ? densities[k] : rho0;
    const std::size_t p =
        ps.add(xi, Kind::fluid, k, file.mass.empty() ? rho * volume : file.mass[i], rho);
    if (!file.velocity.empty())
      for (int d = 0; d < dim; ++d) ps.data(Field::velocity)[dim * p + d] = file.velocity[dim * i + d];
    if (with_pressure && !file.pressure.empty()) ps.data(Field::pressure)[p] = file.pressure[i];
  }
  if (file.size() > 0) {
    double top = -1e300, bottom = 1e300;
    for (std::size_t i = 0; i < file.size(); ++i) {
      top = std::max(top, file.x[dim * i + dim - 1]);
      bottom = std::min(bottom, file.x[dim * i + dim - 1]);
    }
    deepest = std::max(deepest, top - bottom + dp);
  }
  // The vertical extent of each polygon, for its hydrostatic depth and the deepest column.
  std::vector<double> polygon_top, polygon_bottom;
  for (const auto& polygon : g.fluid_polygons) {
    double top = -1e300, bottom = 1e300;
    for (const auto& v : polygon.points) {
      top = std::max(top, v[1]);
      bottom = std::min(bottom, v[1]);
    }
    polygon_top.push_back(top);
    polygon_bottom.push_back(bottom);
  }
  auto add_fluid = [&](const double* x, double top, double height, std::int32_t material) {
    const double rho = densities.at(material);
    const std::size_t p = ps.add(x, Kind::fluid, material, rho * volume, rho);
    deepest = std::max(deepest, height);
    if (with_pressure && g.hydrostatic) ps.data(Field::pressure)[p] = rho * gravity * (top - x[dim - 1]);
  };
  for_each_lattice_point(g, dp, [&](const double* x) {
    bool added = false;
    for (std::size_t q = 0; q < g.fluid.size(); ++q) {
      const Box& b = g.fluid[q];
      bool inside = true;
      for (int d = 0; d < dim; ++d) inside = inside && x[d] > b.lower[d] && x[d] < b.upper[d];
      if (!inside) continue;
      add_fluid(x, b.upper[dim - 1], b.upper[dim - 1] - b.lower[dim - 1],
                material_of(g.fluid_material, q));
      added = true;
      break;
    }
    for (std::size_t q = 0; q < g.fluid_polygons.size() && !added; ++q) {
      if (!inside(g.fluid_polygons[q], {x[0], x[1]})) continue;
      add_fluid(x, polygon_top[q], polygon_top[q] - polygon_bottom[q],
                material_of(g.polygon_material, q));
      added = true;
    }
  });

  // Walls: lattice points outside the tank where every face crossed carries a wall.
  for (long k = (dim == 3 ? -L : 0); k < (dim == 3 ? n[2] + L : 1); ++k)
    for (long j = -L; j < n[1] + L; ++j)
      for (long i = -L; i < n[0] + L; ++i) {
        const long idx[3] = {i, j, k};
        bool outside = false, allowed = true;
        for (int d = 0; d < dim; ++d) {
          if (idx[d] < 0) {
            outside = true;
            allowed = allowed && g.walled[2 * d];
          } else if (idx[d] >= n[d]) {
            outside = true;
            allowed = allowed && g.walled[2 * d + 1];
          }
        }
        if (!outside || !allowed) continue;
        double x[3] = {0, 0, 0};
        for (int d = 0; d < dim; ++d) x[d] = g.tank.lower[d] + (idx[d] + 0.5) * dp;
        ps.add(x, Kind::wall, 0, mass, rho0);
      }
  for (const auto& w : g.line_walls) ps.add(w.x.data(), Kind::wall, 0, mass, rho0);
  if (file.size() > 0) check_overlap(g, ps, dp, g.source_file);
  return deepest;
}

void check_body_overlap(const TankGeometry& g, double dp, const std::vector<int>& body_of_material,
                        const std::vector<std::string>& body_names) {
  const int dim = g.dim;
  auto material_of = [](const std::vector<std::int32_t>& m, std::size_t k) {
    return k < m.size() ? m[k] : 0;
  };
  for_each_lattice_point(g, dp, [&](const double* x) {
    int first_body = -1;
    std::string first_source;
    auto visit = [&](int body, const std::string& source) {
      if (first_body < 0) {
        first_body = body;
        first_source = source;
        return;
      }
      if (body == first_body) return;
      std::ostringstream m;
      m << first_source << " (body " << body_names[first_body] << ") and " << source
        << " (body " << body_names[body] << ") overlap at (";
      for (int d = 0; d < dim; ++d) m << (d ? ", " : "") << x[d];
      m << ") m: two bodies cannot hold the same place";
      throw core::InputError(g.source_file, "geometry.fluid", m.str());
    };
    for (std::size_t q = 0; q < g.fluid.size(); ++q) {
      const Box& b = g.fluid[q];
      bool in = true;
      for (int d = 0; d < dim; ++d) in = in && x[d] > b.lower[d] && x[d] < b.upper[d];
      if (in)
        visit(body_of_material.at(material_of(g.fluid_material, q)),
              "geometry.fluid block " + std::to_string(q + 1));
    }
    for (std::size_t q = 0; q < g.fluid_polygons.size(); ++q)
      if (inside(g.fluid_polygons[q], {x[0], x[1]}))
        visit(body_of_material.at(material_of(g.polygon_material, q)),
              "geometry.fluid_polygons polygon " + std::to_string(q + 1));
  });
}

void fill_wall_fields(const TankGeometry& g, ParticleSet& ps) {
  const int dim = g.dim;
  const double* x = ps.data(Field::position);
  double* mirror = ps.has(Field::wall_mirror) ? ps.data(Field::wall_mirror) : nullptr;
  double* image = ps.has(Field::wall_image) ? ps.data(Field::wall_image) : nullptr;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind()[i] != Kind::wall) continue;
    double M[6] = {1, 1, 1, 0, 0, 0};
    double xi[3] = {0, 0, 0};
    for (int d = 0; d < dim; ++d) {
      const double xd = x[dim * i + d], lo = g.tank.lower[d], hi = g.tank.upper[d];
      const int side = xd < lo ? 1 : xd > hi ? -1 : 0;  // behind the lower / upper face
      M[d] = side != 0 ? -1.0 : 1.0;
      xi[d] = side > 0 ? 2 * lo - xd : side < 0 ? 2 * hi - xd : xd;
    }
    // Tank wall particles stand behind walled faces, and a wall line keeps none there
    // (read_polylines): every other wall particle, inside the tank or past an open face,
    // belongs to a wall line.
    if (!behind_walled_face(g, x + dim * i) && !g.wall_lines.empty()) {
      // A particle of a wall line: its image and mirror in the nearest line.
      WallImage best;
      best.distance = 1e300;
      for (const auto& line : g.wall_lines) {
        const WallImage w = wall_image(line, {x[dim * i], x[dim * i + 1]});
        if (w.distance < best.distance) best = w;
      }
      xi[0] = best.image[0];
      xi[1] = best.image[1];
      M[0] = best.mirror[0];
      M[1] = best.mirror[1];
      M[3] = best.mirror[2];
    }
    if (mirror)
      for (int c = 0; c < 6; ++c) mirror[6 * i + c] = M[c];
    if (image)
      for (int d = 0; d < dim; ++d) image[dim * i + d] = xi[d];
  }
}

}  // namespace geohazard::sph
