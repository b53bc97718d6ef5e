#include "meshes/gmsh_reader.h"

#include <gmsh.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <unordered_map>

#include "core/error.h"
#include "meshes/gmsh_session.h"

namespace geohazard::meshes {

namespace {


/// Runs a gmsh call; gmsh reports errors by throwing a std::string (General.AbortOnError = 2).
template <typename F>
void gmsh_call(const std::string& file, const std::string& key, const std::string& what, F&& f) {
  try {
    f();
  } catch (const std::string& e) {
    throw core::InputError(file, key, what + ": " + e);
  } catch (const core::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw core::InputError(file, key, what + ": " + e.what());
  }
}

std::string group_list(const std::map<std::string, unsigned>& groups) {
  std::string out;
  for (const auto& [name, tag] : groups) out += (out.empty() ? "" : ", ") + ("'" + name + "'");
  return out.empty() ? "none" : out;
}

std::string position(const std::array<double, 2>& p) {
  std::ostringstream s;
  s << "(" << p[0] << ", " << p[1] << ")";
  return s.str();
}

/// z component of (b - a) x (c - a).
double cross(const std::array<double, 2>& a, const std::array<double, 2>& b,
             const std::array<double, 2>& c) {
  return (b[0] - a[0]) * (c[1] - a[1]) - (b[1] - a[1]) * (c[0] - a[0]);
}

int count_triangles(int dim) {
  std::vector<int> types;
  std::vector<std::vector<std::size_t>> tags, nodes;
  gmsh::model::mesh::getElements(types, tags, nodes, dim);
  int n = 0;
  for (std::size_t i = 0; i < types.size(); ++i)
    if (types[i] == 2) n += static_cast<int>(tags[i].size());
  return n;
}

}  // namespace

unsigned GmshMesh::material_id(const std::string& name, const std::string& scene,
                               const std::string& key) const {
  const auto it = materials.find(name);
  if (it == materials.end())
    throw core::InputError(scene, key,
                           "no physical surface '" + name + "' in " + file +
                               "; its physical surfaces are " + group_list(materials));
  return it->second;
}

unsigned GmshMesh::boundary_id(const std::string& name, const std::string& scene,
                               const std::string& key) const {
  const auto it = boundaries.find(name);
  if (it != boundaries.end()) return it->second;
  std::string hint;
  if (interfaces.count(name)) hint = " ('" + name + "' lies inside the domain, not on its boundary)";
  throw core::InputError(scene, key,
                         "no physical curve '" + name + "' on the boundary of " + file + hint +
                             "; its boundary curves are " + group_list(boundaries));
}

GmshMesh read_gmsh(const std::string& file, const std::string& key,
                   const MeshingOptions& options) {
  namespace fs = std::filesystem;
  const std::string ext = fs::path(file).extension().string();
  if (ext != ".geo" && ext != ".msh")
    throw core::InputError(file, key, "unknown mesh file type '" + ext + "', expected .geo or .msh");
  if (!fs::is_regular_file(file)) throw core::InputError(file, key, "mesh file not found");

  GmshSession session;
  GmshMesh mesh;
  mesh.file = file;
  gmsh_call(file, key, "gmsh cannot read the file", [&] { gmsh::open(file); });
  if (ext == ".geo") {
    gmsh_call(file, key, "gmsh cannot mesh the geometry", [&] {
      // Frontal-Delaunay with Blossom recombination; algorithm 8 (frontal for quads) crashes in
      // gmsh 4.8.4 on plain surfaces.
      gmsh::option::setNumber("Mesh.Algorithm", 6);
      gmsh::option::setNumber("Mesh.RecombineAll", 1);
      gmsh::option::setNumber("Mesh.MeshSizeFactor", options.size_factor);
      gmsh::model::mesh::generate(2);
      if (count_triangles(2) > 0) {
        // Recombination left triangles: split every cell into quadrilaterals instead.
        gmsh::model::mesh::clear();
        gmsh::option::setNumber("Mesh.SubdivisionAlgorithm", 1);
        gmsh::model::mesh::generate(2);
      }
    });
  }

  // Physical groups and their names.
  gmsh::vectorpair groups;
  std::unordered_map<int, unsigned> surface_group;  // surface entity -> physical tag
  std::vector<std::pair<int, unsigned>> curve_groups;  // (curve entity, physical tag)
  std::map<unsigned, std::string> curve_names;
  gmsh_call(file, key, "gmsh cannot list the physical groups", [&] {
    gmsh::model::getPhysicalGroups(groups);
    for (const auto& [dim, tag] : groups) {
      if (dim != 1 && dim != 2) continue;
      std::string name;
      gmsh::model::getPhysicalName(dim, tag, name);
      const std::string what = dim == 2 ? "physical surface" : "physical curve";
      if (name.empty())
        throw core::InputError(file, key, what + " " + std::to_string(tag) +
                                              " has no name; the scene addresses groups by name");
      std::vector<int> entities;
      gmsh::model::getEntitiesForPhysicalGroup(dim, tag, entities);
      if (dim == 2) {
        if (!mesh.materials.emplace(name, tag).second)
          throw core::InputError(file, key, "two physical surfaces are named '" + name + "'");
        for (int e : entities)
          if (!surface_group.emplace(e, tag).second)
            throw core::InputError(file, key, "surface " + std::to_string(e) +
                                                  " belongs to two physical surfaces");
      } else {
        for (const auto& [t, n] : curve_names)
          if (n == name)
            throw core::InputError(file, key, "two physical curves are named '" + name + "'");
        curve_names[tag] = name;
        for (int e : entities) curve_groups.emplace_back(e, tag);
      }
    }
  });
  if (mesh.materials.empty())
    throw core::InputError(file, key, "the mesh has no physical surface: name each material "
                                      "region with Physical Surface(\"name\")");

  // Nodes.
  std::vector<std::size_t> node_tags;
  std::vector<double> coords, parametric;
  gmsh_call(file, key, "gmsh cannot list the nodes", [&] {
    gmsh::model::mesh::getNodes(node_tags, coords, parametric, -1, -1, false, false);
  });
  std::unordered_map<std::size_t, std::size_t> node_of_tag;
  for (std::size_t i = 0; i < node_tags.size(); ++i) {
    node_of_tag[node_tags[i]] = i;
    for (int d = 0; d < 3; ++d)
      if (!std::isfinite(coords[3 * i + d]))
        throw core::InputError(file, key,
                               "node " + std::to_string(node_tags[i]) + " has the " + "xyz"[d] +
                                   " coordinate " + std::to_string(coords[3 * i + d]) +
                                   ", not a finite number");
  }
  std::vector<long> vertex_of_node(node_tags.size(), -1);
  auto vertex = [&](std::size_t tag) -> unsigned {
    const std::size_t n = node_of_tag.at(tag);
    if (vertex_of_node[n] < 0) {
      vertex_of_node[n] = static_cast<long>(mesh.points.size());
      mesh.points.push_back({coords[3 * n], coords[3 * n + 1]});
    }
    return static_cast<unsigned>(vertex_of_node[n]);
  };

  // Cells, surface by surface.
  gmsh::vectorpair surfaces;
  gmsh::model::getEntities(surfaces, 2);
  if (surfaces.empty()) throw core::InputError(file, key, "the geometry has no surface");
  for (const auto& [dim, s] : surfaces) {
    std::vector<int> types;
    std::vector<std::vector<std::size_t>> tags, nodes;
    gmsh_call(file, key, "gmsh cannot list the cells",
              [&, s = s] { gmsh::model::mesh::getElements(types, tags, nodes, 2, s); });
    std::size_t n_cells = 0;
    for (const auto& t : tags) n_cells += t.size();
    const auto group = surface_group.find(s);
    if (group == surface_group.end()) {
      if (n_cells == 0) continue;  // a .msh keeps only grouped cells; geometry-only surfaces
      throw core::InputError(file, key, "surface " + std::to_string(s) +
                                            " belongs to no physical surface, so its cells "
                                            "would have no material");
    }
    if (n_cells == 0) {
      std::string name;
      for (const auto& [n, t] : mesh.materials)
        if (t == group->second) name = n;
      throw core::InputError(file, key, "surface " + std::to_string(s) + " of physical surface '" +
                                            name + "' has no cells: unmeshed region");
    }
    for (std::size_t k = 0; k < types.size(); ++k) {
      if (types[k] == 2)
        throw core::InputError(file, key, "surface " + std::to_string(s) + " holds " +
                                              std::to_string(tags[k].size()) +
                                              " triangles; deal.II needs quadrilaterals "
                                              "(mesh with Mesh.RecombineAll = 1)");
      if (types[k] != 3)
        throw core::InputError(file, key, "surface " + std::to_string(s) + " holds cells of "
                                              "gmsh element type " + std::to_string(types[k]) +
                                              "; only 4-node quadrilaterals (type 3) are read");
      for (std::size_t c = 0; c < tags[k].size(); ++c) {
        std::array<unsigned, 4> q;
        for (int v = 0; v < 4; ++v) q[v] = vertex(nodes[k][4 * c + v]);
        const auto& P = mesh.points;
        const double j[4] = {cross(P[q[0]], P[q[1]], P[q[3]]), cross(P[q[1]], P[q[2]], P[q[0]]),
                             cross(P[q[2]], P[q[3]], P[q[1]]), cross(P[q[3]], P[q[0]], P[q[2]])};
        double scale = 0;
        for (int v = 0; v < 4; ++v) {
          const auto& a = P[q[v]];
          const auto& b = P[q[(v + 1) % 4]];
          scale = std::max(scale, std::hypot(b[0] - a[0], b[1] - a[1]));
        }
        const double tol = 1e-10 * scale * scale;
        const bool ccw = std::all_of(j, j + 4, [&](double x) { return x > tol; });
        const bool cw = std::all_of(j, j + 4, [&](double x) { return x < -tol; });
        if (!ccw && !cw)
          throw core::InputError(file, key, "cell " + std::to_string(tags[k][c]) + " at " +
                                                position(P[q[0]]) +
                                                " is inverted (self-intersecting or degenerate: "
                                                "its corner Jacobians change sign)");
        if (cw) std::swap(q[1], q[3]);
        mesh.quads.push_back(q);
        mesh.quad_material.push_back(group->second);
      }
    }
  }
  if (mesh.quads.empty()) throw core::InputError(file, key, "the mesh has no cells");

  // Physical curves: edges on the outer boundary give boundary ids, others are interfaces.
  std::map<std::pair<unsigned, unsigned>, int> edge_count;
  for (const auto& q : mesh.quads)
    for (int v = 0; v < 4; ++v) {
      const unsigned a = q[v], b = q[(v + 1) % 4];
      ++edge_count[{std::min(a, b), std::max(a, b)}];
    }
  for (const auto& [curve, tag] : curve_groups) {
    std::vector<std::size_t> line_tags, line_nodes;
    gmsh_call(file, key, "gmsh cannot list the boundary lines",
              [&, c = curve] { gmsh::model::mesh::getElementsByType(1, line_tags, line_nodes, c); });
    bool on_boundary = false;
    for (std::size_t l = 0; l < line_tags.size(); ++l) {
      const auto na = node_of_tag.find(line_nodes[2 * l]);
      const auto nb = node_of_tag.find(line_nodes[2 * l + 1]);
      if (na == node_of_tag.end() || nb == node_of_tag.end()) continue;
      const long va = vertex_of_node[na->second], vb = vertex_of_node[nb->second];
      if (va < 0 || vb < 0) continue;
      const unsigned a = static_cast<unsigned>(std::min(va, vb));
      const unsigned b = static_cast<unsigned>(std::max(va, vb));
      const auto e = edge_count.find({a, b});
      if (e == edge_count.end() || e->second != 1) continue;
      mesh.boundary_edges.push_back({a, b, tag});
      on_boundary = true;
    }
    (on_boundary ? mesh.boundaries : mesh.interfaces)[curve_names[tag]] = tag;
  }
  for (const auto& [name, tag] : mesh.boundaries) mesh.interfaces.erase(name);
  return mesh;
}

}  // namespace geohazard::meshes
