#include "sph/geometry.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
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
  s.add_real(section, "open_margin", 0.5, 0, 100, "-",
             "the domain extends past each open tank face by this fraction of the tank size "
             "there; particles leaving the domain are removed");
}

TankGeometry read_geometry(const core::Parameters& prm, int dim, double dp, double support) {
  const std::string& file = prm.source_file();
  TankGeometry g;
  g.dim = dim;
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
  for (const auto& t : prm.tuples("geometry.fluid")) {
    Box b = to_box(t, dim, file, "geometry.fluid");
    for (int d = 0; d < dim; ++d)
      if (b.lower[d] < g.tank.lower[d] - 1e-12 || b.upper[d] > g.tank.upper[d] + 1e-12)
        throw core::InputError(file, "geometry.fluid", "fluid block lies outside the tank");
    g.fluid.push_back(b);
  }
  if (g.fluid.empty())
    throw core::InputError(file, "geometry.fluid", "the scene has no fluid block (empty domain)");
  g.hydrostatic = prm.text("geometry.initial_pressure") == "hydrostatic";
  const double margin = prm.real("geometry.open_margin");
  for (int d = 0; d < dim; ++d) {
    const double size = g.tank.upper[d] - g.tank.lower[d];
    const double wall = g.wall_layers * dp;
    g.domain.lower[d] = g.tank.lower[d] - (g.walled[2 * d] ? wall : margin * size + wall);
    g.domain.upper[d] = g.tank.upper[d] + (g.walled[2 * d + 1] ? wall : margin * size + wall);
  }
  return g;
}

double fill_particles(const TankGeometry& g, double dp, double rho0, double gravity,
                      ParticleSet& ps) {
  const int dim = g.dim;
  const double mass = rho0 * std::pow(dp, dim);
  std::array<long, 3> n{{1, 1, 1}};
  for (int d = 0; d < dim; ++d) n[d] = std::lround((g.tank.upper[d] - g.tank.lower[d]) / dp);
  const long L = g.wall_layers;
  const bool with_pressure = ps.has(Field::pressure);
  double deepest = 0;

  // Fluid: lattice points inside a block; a point inside several blocks is made once.
  for (long k = 0; k < (dim == 3 ? n[2] : 1); ++k)
    for (long j = 0; j < n[1]; ++j)
      for (long i = 0; i < n[0]; ++i) {
        const long idx[3] = {i, j, k};
        double x[3] = {0, 0, 0};
        for (int d = 0; d < dim; ++d) x[d] = g.tank.lower[d] + (idx[d] + 0.5) * dp;
        for (const auto& b : g.fluid) {
          bool inside = true;
          for (int d = 0; d < dim; ++d) inside = inside && x[d] > b.lower[d] && x[d] < b.upper[d];
          if (!inside) continue;
          const std::size_t p = ps.add(x, Kind::fluid, 0, mass, rho0);
          const double depth = b.upper[dim - 1] - x[dim - 1];
          deepest = std::max(deepest, b.upper[dim - 1] - b.lower[dim - 1]);
          if (with_pressure && g.hydrostatic) ps.data(Field::pressure)[p] = rho0 * gravity * depth;
          break;
        }
      }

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
  return deepest;
}

void fill_wall_fields(const TankGeometry& g, ParticleSet& ps) {
  const int dim = g.dim;
  const double* x = ps.data(Field::position);
  double* n = ps.has(Field::wall_normal) ? ps.data(Field::wall_normal) : nullptr;
  double* image = ps.has(Field::wall_image) ? ps.data(Field::wall_image) : nullptr;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind()[i] != Kind::wall) continue;
    for (int d = 0; d < dim; ++d) {
      const double xd = x[dim * i + d], lo = g.tank.lower[d], hi = g.tank.upper[d];
      const int side = xd < lo ? 1 : xd > hi ? -1 : 0;  // behind the lower / upper face
      if (n) n[dim * i + d] = side;
      if (image) image[dim * i + d] = side > 0 ? 2 * lo - xd : side < 0 ? 2 * hi - xd : xd;
    }
  }
}

}  // namespace geohazard::sph
