#include "meshes/profile_mesh.h"

#include <gmsh.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <set>
#include <sstream>

#include "core/error.h"
#include "core/machine.h"
#include "meshes/gmsh_reader.h"
#include "meshes/gmsh_session.h"

namespace geohazard::meshes {

namespace {

namespace fs = std::filesystem;

/// A trapezoid between two consecutive distinct polylines over one interval [x_k, x_k+1].
struct Cell {
  std::size_t k = 0;      ///< interval
  double lo[2] = {0, 0};  ///< bottom z at x_k and x_k+1 [m]
  double hi[2] = {0, 0};  ///< top z at x_k and x_k+1 [m]
  std::string material;
  std::string bottom_label, top_label;  ///< physical curve of the bottom and top edge ("" none)
};

/// The cut of the profile into cells, and the cells merged into plane surfaces.
class ProfileGeometry {
 public:
  explicit ProfileGeometry(const Profile& p) : p_(p) {
    build_breakpoints();
    build_values();
    build_cells();
    merge_cells();
  }

  std::string geo(double mesh_size, const std::string& source,
                  const std::map<int, int>& surface_algorithm);

 private:
  void build_breakpoints();
  void build_values();
  void build_cells();
  void merge_cells();

  /// z of function f at x: 0 the base, 1..n interfaces from the bottom up, n+1 the surface,
  /// n+2 the water table.
  double raw(std::size_t f, double x) const {
    if (f == 0) return p_.base;
    if (f <= n_if_) return p_.interfaces[n_if_ - f].z(x);
    if (f == n_if_ + 1) return p_.surface.z(x);
    return p_.water_table->z(x);
  }
  std::string polyline_of(std::size_t f) const {
    if (f <= n_if_) return p_.interfaces[n_if_ - f].name;
    return "surface";
  }
  std::string side_label(const std::string& side, double z_mid) const {
    if (!p_.water_table) return side;
    const double x = side == "left" ? p_.left : p_.right;
    return side + (z_mid <= p_.water_table->z(x) ? "_below_water" : "_above_water");
  }

  const Profile& p_;
  std::size_t n_if_ = p_.interfaces.size();
  std::size_t surface_ = n_if_ + 1, water_ = n_if_ + 2;
  double tol_ = 0;
  std::vector<double> xs_;                                                  // breakpoints
  std::vector<std::vector<double>> z_;                                      // z_[k][f]
  std::vector<std::vector<Cell>> cells_;                                    // cells_[k], bottom up
  std::vector<std::vector<std::pair<std::size_t, std::size_t>>> polygons_;  // (k, index) chains
};

void ProfileGeometry::build_breakpoints() {
  double z_range = std::abs(p_.base);
  for (std::size_t f = 1; f <= n_if_ + 1 + (p_.water_table ? 1 : 0); ++f)
    for (double x : {p_.left, p_.right}) z_range = std::max(z_range, std::abs(raw(f, x)));
  tol_ = 1e-9 * std::max(p_.right - p_.left, z_range);

  std::set<double> xs{p_.left, p_.right};
  auto add_vertices = [&](const ProfilePolyline& poly) {
    for (const auto& pt : poly.points)
      if (pt[0] > p_.left && pt[0] < p_.right) xs.insert(pt[0]);
  };
  add_vertices(p_.surface);
  for (const auto& i : p_.interfaces) add_vertices(i);
  if (p_.water_table) {
    add_vertices(*p_.water_table);
    // Where the water table crosses a layer polyline: every function is linear between
    // consecutive breakpoints, so the crossing is exact.
    const std::vector<double> v(xs.begin(), xs.end());
    for (std::size_t k = 0; k + 1 < v.size(); ++k)
      for (std::size_t f = 0; f <= surface_; ++f) {
        const double d0 = raw(water_, v[k]) - raw(f, v[k]);
        const double d1 = raw(water_, v[k + 1]) - raw(f, v[k + 1]);
        if ((d0 > tol_ && d1 < -tol_) || (d0 < -tol_ && d1 > tol_))
          xs.insert(v[k] + d0 / (d0 - d1) * (v[k + 1] - v[k]));
      }
  }
  for (double x : xs)
    if (xs_.empty() || x - xs_.back() > tol_) xs_.push_back(x);
  xs_.back() = p_.right;
}

void ProfileGeometry::build_values() {
  const std::size_t n_f = p_.water_table ? water_ + 1 : surface_ + 1;
  z_.assign(xs_.size(), std::vector<double>(n_f));
  for (std::size_t k = 0; k < xs_.size(); ++k) {
    auto& z = z_[k];
    for (std::size_t f = 0; f < n_f; ++f) z[f] = raw(f, xs_[k]);
    // Layers ordered and clipped to [base, surface]; values within tol are made equal, so that
    // touching polylines share their points exactly.
    for (std::size_t f = 1; f <= surface_; ++f) {
      z[f] = std::max(z[f], z[f - 1]);
      if (f < surface_) z[f] = std::min(z[f], z[surface_]);
      if (z[f] - z[f - 1] <= tol_) z[f] = z[f - 1];
    }
    if (p_.water_table)
      for (std::size_t f = 0; f <= surface_; ++f)
        if (std::abs(z[water_] - z[f]) <= tol_) z[water_] = z[f];
  }
}

void ProfileGeometry::build_cells() {
  cells_.resize(xs_.size() - 1);
  for (std::size_t k = 0; k + 1 < xs_.size(); ++k) {
    const auto& a = z_[k];
    const auto& b = z_[k + 1];
    std::vector<std::size_t> order;  // functions present, bottom up
    for (std::size_t f = 0; f <= surface_; ++f) order.push_back(f);
    bool water_here = false;
    if (p_.water_table) {
      const double w0 = a[water_], w1 = b[water_];
      water_here = w0 >= a[0] && w1 >= b[0] && w0 <= a[surface_] && w1 <= b[surface_] &&
                   !(w0 == a[surface_] && w1 == b[surface_]) && !(w0 == a[0] && w1 == b[0]);
      if (water_here) {
        std::size_t pos = 0;
        while (pos <= surface_ && !(a[pos] >= w0 && b[pos] >= w1)) ++pos;
        order.insert(order.begin() + static_cast<long>(pos), water_);
      }
    }
    // Groups of functions that coincide over the interval.
    std::vector<std::vector<std::size_t>> groups;
    for (std::size_t f : order) {
      if (!groups.empty()) {
        const std::size_t g = groups.back().front();
        if (a[g] == a[f] && b[g] == b[f]) {
          groups.back().push_back(f);
          continue;
        }
      }
      groups.push_back({f});
    }
    auto label = [&](const std::vector<std::size_t>& g) -> std::string {
      auto has = [&](std::size_t f) { return std::find(g.begin(), g.end(), f) != g.end(); };
      if (has(surface_)) {
        if (!p_.water_table) return "surface";
        const double w = raw(water_, xs_[k]) + raw(water_, xs_[k + 1]);
        return w >= a[surface_] + b[surface_] - 2 * tol_ ? "surface_below_water"
                                                         : "surface_above_water";
      }
      if (has(0)) return "base";
      if (has(water_) && water_here) return "water_table";
      return "";
    };
    for (std::size_t j = 0; j + 1 < groups.size(); ++j) {
      Cell c;
      c.k = k;
      c.lo[0] = a[groups[j].front()];
      c.lo[1] = b[groups[j].front()];
      c.hi[0] = a[groups[j + 1].front()];
      c.hi[1] = b[groups[j + 1].front()];
      // The material below the lowest layer polyline at or above the cell's top.
      for (std::size_t g = j + 1; g < groups.size() && c.material.empty(); ++g)
        for (std::size_t f : groups[g])
          if (f != water_) {
            c.material = p_.material_below.at(polyline_of(f));
            break;
          }
      c.bottom_label = label(groups[j]);
      c.top_label = label(groups[j + 1]);
      cells_[k].push_back(c);
    }
  }
}

void ProfileGeometry::merge_cells() {
  // Cells of one material that share a vertical edge of positive length form one surface;
  // each cell has at most one such neighbour on each side, so a surface is a chain.
  for (std::size_t k = 0; k < cells_.size(); ++k)
    for (std::size_t i = 0; i < cells_[k].size(); ++i) {
      const Cell& c = cells_[k][i];
      bool continues = false;
      if (k > 0)
        for (const Cell& l : cells_[k - 1])
          if (l.lo[1] == c.lo[0] && l.hi[1] == c.hi[0] && c.hi[0] > c.lo[0] &&
              l.material == c.material)
            continues = true;
      if (continues) continue;  // part of a chain started further left
      std::vector<std::pair<std::size_t, std::size_t>> chain{{k, i}};
      for (std::size_t kk = k + 1; kk < cells_.size(); ++kk) {
        const Cell& last = cells_[chain.back().first][chain.back().second];
        if (last.hi[1] <= last.lo[1]) break;
        bool found = false;
        for (std::size_t n = 0; n < cells_[kk].size() && !found; ++n) {
          const Cell& r = cells_[kk][n];
          if (r.lo[0] == last.lo[1] && r.hi[0] == last.hi[1] && r.material == last.material) {
            chain.emplace_back(kk, n);
            found = true;
          }
        }
        if (!found) break;
      }
      polygons_.push_back(chain);
    }
}

std::string ProfileGeometry::geo(double mesh_size, const std::string& source,
                                 const std::map<int, int>& surface_algorithm) {
  // Points: every cell corner, by breakpoint and z.
  std::vector<std::set<double>> heights(xs_.size());
  for (const auto& column : cells_)
    for (const Cell& c : column) {
      heights[c.k].insert({c.lo[0], c.hi[0]});
      heights[c.k + 1].insert({c.lo[1], c.hi[1]});
    }
  std::map<std::pair<std::size_t, double>, int> point_id;
  std::vector<std::pair<std::size_t, double>> points;
  auto point = [&](std::size_t k, double z) {
    const auto [it, added] = point_id.emplace(std::make_pair(k, z), 0);
    if (added) {
      points.emplace_back(k, z);
      it->second = static_cast<int>(points.size());
    }
    return it->second;
  };
  struct Line {
    int a, b;
    std::string label;
  };
  std::vector<Line> lines;
  std::map<std::pair<int, int>, int> line_id;
  auto line = [&](int a, int b, const std::string& label) {
    const auto key = std::make_pair(std::min(a, b), std::max(a, b));
    const auto it = line_id.find(key);
    if (it != line_id.end()) return lines[it->second - 1].a == a ? it->second : -it->second;
    lines.push_back({a, b, label});
    line_id[key] = static_cast<int>(lines.size());
    return static_cast<int>(lines.size());
  };

  struct Loop {
    std::vector<int> lines;
    std::string material;
  };
  std::vector<Loop> loops;
  for (const auto& chain : polygons_) {
    // Walk counter-clockwise: bottom left to right, right side up, top right to left, left
    // side down. Each vertex carries the label of the edge that leaves it.
    std::vector<std::pair<int, std::string>> walk;
    const Cell& first = cells_[chain.front().first][chain.front().second];
    const Cell& last = cells_[chain.back().first][chain.back().second];
    const std::size_t k0 = first.k, k1 = last.k + 1;
    for (const auto& [k, i] : chain)
      walk.emplace_back(point(k, cells_[k][i].lo[0]), cells_[k][i].bottom_label);
    const std::string right = k1 == xs_.size() - 1 ? "right" : "";
    const std::string left = k0 == 0 ? "left" : "";
    auto side = [&](const std::string& s, double z0, double z1) {
      return s.empty() ? s : side_label(s, 0.5 * (z0 + z1));
    };
    {
      std::vector<double> up{last.lo[1]};
      for (double z : heights[k1])
        if (z > last.lo[1] && z < last.hi[1]) up.push_back(z);
      up.push_back(last.hi[1]);
      for (std::size_t j = 0; j + 1 < up.size(); ++j)
        walk.emplace_back(point(k1, up[j]), side(right, up[j], up[j + 1]));
    }
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const Cell& c = cells_[it->first][it->second];
      walk.emplace_back(point(c.k + 1, c.hi[1]), c.top_label);
    }
    {
      std::vector<double> down{first.hi[0]};
      for (auto it = heights[k0].rbegin(); it != heights[k0].rend(); ++it)
        if (*it < first.hi[0] && *it > first.lo[0]) down.push_back(*it);
      down.push_back(first.lo[0]);
      for (std::size_t j = 0; j + 1 < down.size(); ++j)
        walk.emplace_back(point(k0, down[j]), side(left, down[j], down[j + 1]));
    }
    Loop loop;
    loop.material = first.material;
    for (std::size_t j = 0; j < walk.size(); ++j) {
      const int a = walk[j].first, b = walk[(j + 1) % walk.size()].first;
      if (a != b) loop.lines.push_back(line(a, b, walk[j].second));
    }
    loops.push_back(loop);
  }

  std::ostringstream out;
  out << std::setprecision(15);
  out << "// " << p_.name << ": generated by `geohazard mesh " << source << "`; edit the CSV and"
      << " run it again\n// rather than this file.\n";
  out << "// Extent x in [" << p_.left << ", " << p_.right << "] m, base z = " << p_.base
      << " m. Materials from the top down:";
  for (const auto& m : p_.materials()) out << " " << m;
  out << ".\n";
  if (p_.water_table)
    out << "// Water table from polyline 'water_table': \"water_table\" inside the domain, the "
           "sides\n"
           "// and the surface split into *_below_water / *_above_water at it.\n";
  out << "lc = " << mesh_size << ";\n";
  for (std::size_t i = 0; i < points.size(); ++i) {
    // Where a layer is thinner than lc, the cells at its points shrink to its thickness (down
    // to lc / 100): a neck meshed at lc folds quadrilaterals over each other.
    const auto& [k, z] = points[i];
    double gap = mesh_size;
    const auto it = heights[k].find(z);
    if (it != heights[k].begin()) gap = std::min(gap, z - *std::prev(it));
    if (std::next(it) != heights[k].end()) gap = std::min(gap, *std::next(it) - z);
    const double factor = std::max(0.01, gap / mesh_size);
    out << "Point(" << i + 1 << ") = {" << xs_[k] << ", " << z << ", 0, ";
    if (factor < 1)
      out << std::setprecision(2) << factor << std::setprecision(15) << " * lc};\n";
    else
      out << "lc};\n";
  }
  for (std::size_t i = 0; i < lines.size(); ++i)
    out << "Line(" << i + 1 << ") = {" << lines[i].a << ", " << lines[i].b << "};\n";
  auto list = [](const std::vector<int>& v) {
    std::ostringstream s;
    for (std::size_t i = 0; i < v.size(); ++i) s << (i ? ", " : "") << v[i];
    return s.str();
  };
  std::vector<int> all;
  for (std::size_t i = 0; i < loops.size(); ++i) {
    out << "Curve Loop(" << i + 1 << ") = {" << list(loops[i].lines) << "};\n";
    out << "Plane Surface(" << i + 1 << ") = {" << i + 1 << "};\n";
    all.push_back(static_cast<int>(i + 1));
  }
  out << "Recombine Surface {" << list(all) << "};\n";
  for (const auto& [surface, algorithm] : surface_algorithm)
    out << "MeshAlgorithm Surface {" << surface << "} = " << algorithm
        << ";  // the default folded cells here\n";
  for (const auto& m : p_.materials()) {
    std::vector<int> s;
    for (std::size_t i = 0; i < loops.size(); ++i)
      if (loops[i].material == m) s.push_back(static_cast<int>(i + 1));
    if (!s.empty()) out << "Physical Surface(\"" << m << "\") = {" << list(s) << "};\n";
  }
  for (const char* name : {"base", "left", "left_below_water", "left_above_water", "right",
                           "right_below_water", "right_above_water", "surface",
                           "surface_below_water", "surface_above_water", "water_table"}) {
    std::vector<int> c;
    for (std::size_t i = 0; i < lines.size(); ++i)
      if (lines[i].label == name) c.push_back(static_cast<int>(i + 1));
    if (!c.empty()) out << "Physical Curve(\"" << name << "\") = {" << list(c) << "};\n";
  }
  return out.str();
}


/// Result of one meshing.
struct MeshingOutcome {
  bool subdivided = false;  ///< recombination left triangles: every cell was split into four
  /// Surfaces with folded cells (quadrilaterals whose orientation is opposite to that of the
  /// rest of their surface), with the number of such cells and one corner of one of them.
  std::map<int, std::pair<std::size_t, std::array<double, 2>>> folded;
};

/// Meshes geo into msh with the options read_gmsh uses for a `.geo` (meshes/gmsh_reader.cc).
MeshingOutcome mesh_geo(const std::string& geo, const std::string& msh, const std::string& name) {
  MeshingOutcome outcome;
  try {
    GmshSession session;
    gmsh::open(geo);
    gmsh::option::setNumber("Mesh.Algorithm", 6);
    gmsh::option::setNumber("Mesh.RecombineAll", 1);
    gmsh::model::mesh::generate(2);
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> tags, nodes;
    gmsh::model::mesh::getElements(types, tags, nodes, 2);
    if (std::find(types.begin(), types.end(), 2) != types.end()) {
      gmsh::model::mesh::clear();
      gmsh::option::setNumber("Mesh.SubdivisionAlgorithm", 1);
      gmsh::model::mesh::generate(2);
      outcome.subdivided = true;
    }
    std::vector<std::size_t> node_tags;
    std::vector<double> coords, parametric;
    gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, false, false);
    std::map<std::size_t, std::array<double, 2>> xz;
    for (std::size_t i = 0; i < node_tags.size(); ++i)
      xz[node_tags[i]] = {coords[3 * i], coords[3 * i + 1]};
    gmsh::vectorpair surfaces;
    gmsh::model::getEntities(surfaces, 2);
    for (const auto& [dim, tag] : surfaces) {
      gmsh::model::mesh::getElements(types, tags, nodes, 2, tag);
      std::vector<std::array<double, 2>> positive, negative;
      for (std::size_t t = 0; t < types.size(); ++t) {
        if (types[t] != 3) continue;
        for (std::size_t c = 0; c < tags[t].size(); ++c) {
          double area = 0;
          for (int v = 0; v < 4; ++v) {
            const auto& a = xz.at(nodes[t][4 * c + v]);
            const auto& b = xz.at(nodes[t][4 * c + (v + 1) % 4]);
            area += a[0] * b[1] - b[0] * a[1];
          }
          (area > 0 ? positive : negative).push_back(xz.at(nodes[t][4 * c]));
        }
      }
      const auto& minority = positive.size() < negative.size() ? positive : negative;
      if (!minority.empty()) outcome.folded[tag] = {minority.size(), minority.front()};
    }
    gmsh::write(msh);
  } catch (const std::string& e) {
    throw core::InputError(name, "", "gmsh cannot mesh the profile: " + e);
  }
  return outcome;
}

}  // namespace

std::string profile_geo(const Profile& profile, double mesh_size, const std::string& source,
                        const std::map<int, int>& surface_algorithm) {
  return ProfileGeometry(profile).geo(mesh_size, source, surface_algorithm);
}

void check_mesh_memory(const Profile& profile, double mesh_size) {
  // The model's area under the ground surface (trapezoids between the surface's points, level
  // beyond its ends) over the cell area gives the cells gmsh would make; at a floor of 1 kB a
  // cell (gmsh's own storage while it meshes; the FEM stage needs several times more), a size
  // that cannot fit is refused before gmsh starts.
  std::vector<double> xs = {profile.left, profile.right};
  for (const auto& q : profile.surface.points)
    if (q[0] > profile.left && q[0] < profile.right) xs.push_back(q[0]);
  std::sort(xs.begin(), xs.end());
  double area = 0;
  for (std::size_t k = 0; k + 1 < xs.size(); ++k)
    area += 0.5 * (xs[k + 1] - xs[k]) *
            (profile.surface.z(xs[k]) + profile.surface.z(xs[k + 1]) - 2 * profile.base);
  const double cells = area / (mesh_size * mesh_size), floor_bytes = 1e3;
  const double memory = core::physical_memory_bytes();
  if (cells * floor_bytes <= memory) return;
  std::ostringstream m;
  m.precision(3);
  m << "a mesh size of " << mesh_size << " m makes about " << cells << " cells of the " << area
    << " m2 profile, at least " << cells * floor_bytes / 1e9
    << " GB at 1 kB a cell, more than this machine's " << memory / 1e9
    << " GB of memory: a larger mesh size";
  throw core::InputError(profile.file, "mesh_size", m.str());
}

ProfileMeshSummary mesh_profile(const std::string& csv, const ProfileMeshOptions& options) {
  const Profile profile = read_profile(csv);
  ProfileMeshSummary s;
  s.profile = profile.name;
  s.mesh_size = options.mesh_size > 0 ? options.mesh_size : profile.mesh_size;
  if (s.mesh_size <= 0)
    throw core::InputError(csv, "", "no mesh size: add '# mesh_size = H' or pass --size H");
  check_mesh_memory(profile, s.mesh_size);
  s.geo =
      options.output.empty() ? fs::path(csv).replace_extension(".geo").string() : options.output;
  if (fs::path(s.geo).extension() != ".geo")
    throw core::InputError(s.geo, "", "the output must be a .geo file");
  s.msh = fs::path(s.geo).replace_extension(".msh").string();
  const fs::path dir = fs::absolute(s.geo).parent_path();
  if (!fs::is_directory(dir))
    throw core::InputError(s.geo, "", "the output folder " + dir.string() + " does not exist");
  for (const auto& f : {s.geo, s.msh}) {
    if (fs::exists(f) && !fs::is_regular_file(f))
      throw core::InputError(f, "", "exists and is not a regular file");
    if (fs::exists(f) && !options.overwrite)
      throw core::InputError(f, "", "exists; pass --overwrite to replace it");
  }

  const std::string stem =
      "." + fs::path(s.geo).stem().string() + ".tmp-" + std::to_string(getpid());
  const std::string geo_tmp = (dir / (stem + ".geo")).string();
  const std::string msh_tmp = (dir / (stem + ".msh")).string();
  try {
    // gmsh's Frontal-Delaunay can fold cells in thin wedges (where a layer or the water table
    // meets the ground at a small angle); such surfaces are meshed again with Delaunay, then
    // MeshAdapt, recorded in the .geo so that read_gmsh makes the same mesh.
    std::map<int, int> algorithm;
    for (int attempt = 0;; ++attempt) {
      {
        std::ofstream out(geo_tmp, std::ios::trunc);
        out << profile_geo(profile, s.mesh_size, fs::path(csv).filename().string(), algorithm);
        out.flush();
        if (!out) throw core::InputError(s.geo, "", "cannot write " + geo_tmp);
      }
      const MeshingOutcome outcome = mesh_geo(geo_tmp, msh_tmp, csv);
      s.subdivided = outcome.subdivided;
      if (outcome.folded.empty()) break;
      for (const auto& [surface, fold] : outcome.folded) {
        int& a = algorithm[surface];
        if (a == 1) {
          std::ostringstream where;
          where << "(" << fold.second[0] << ", " << fold.second[1] << ")";
          throw core::InputError(csv, "", "gmsh folds " + std::to_string(fold.first) +
                                              " cells of surface " + std::to_string(surface) +
                                              " near " + where.str() +
                                              " with every algorithm; try another --size");
        }
        a = a == 0 ? 5 : 1;
      }
    }
    const GmshMesh mesh = read_gmsh(msh_tmp, "");
    s.n_cells = mesh.quads.size();
    for (const auto& [name, tag] : mesh.materials) {
      s.material_cells[name] = 0;
      s.material_area[name] = 0;
      for (std::size_t c = 0; c < mesh.quads.size(); ++c) {
        if (mesh.quad_material[c] != tag) continue;
        ++s.material_cells[name];
        for (int v = 0; v < 4; ++v) {
          const auto& a = mesh.points[mesh.quads[c][v]];
          const auto& b = mesh.points[mesh.quads[c][(v + 1) % 4]];
          s.material_area[name] += 0.5 * (a[0] * b[1] - b[0] * a[1]);
        }
      }
    }
    for (const auto& [name, tag] : mesh.boundaries) s.boundaries.push_back(name);
    for (const auto& [name, tag] : mesh.interfaces) s.interfaces.push_back(name);
    if (std::rename(geo_tmp.c_str(), s.geo.c_str()) != 0 ||
        std::rename(msh_tmp.c_str(), s.msh.c_str()) != 0)
      throw std::runtime_error("cannot rename the temporary files to " + s.geo + " and " + s.msh);
  } catch (...) {
    std::error_code ec;
    fs::remove(geo_tmp, ec);
    fs::remove(msh_tmp, ec);
    throw;
  }
  return s;
}

std::string describe(const ProfileMeshSummary& s) {
  std::ostringstream out;
  auto join = [](const std::vector<std::string>& v) {
    std::string r;
    for (const auto& x : v) r += (r.empty() ? "" : ", ") + x;
    return r.empty() ? std::string("none") : r;
  };
  out << "profile " << s.profile << ": " << s.n_cells << " quadrilaterals (cell size "
      << s.mesh_size << " m";
  if (s.subdivided)
    out << "; recombination left triangles, so every cell was split into four, of about "
        << 0.5 * s.mesh_size << " m";
  out << ")\n";
  for (const auto& [name, n] : s.material_cells)
    out << "  material " << name << ": " << n << " cells, " << std::fixed << std::setprecision(2)
        << s.material_area.at(name) << " m^2\n"
        << std::defaultfloat;
  out << "  boundaries: " << join(s.boundaries) << "\n";
  out << "  interfaces: " << join(s.interfaces) << "\n";
  out << "wrote " << s.geo << "\nwrote " << s.msh << "\n";
  return out.str();
}

}  // namespace geohazard::meshes
