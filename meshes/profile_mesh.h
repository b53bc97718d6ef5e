#pragma once
/// From a survey profile (meshes/profile.h) to a gmsh `.geo` with named physical groups, and its
/// quadrilateral mesh (`geohazard mesh`). Free of deal.II and gmsh headers.
///
/// The domain is the region between the base and the ground surface over [left, right]. It is
/// cut along every interface and along the water table into plane surfaces, one per material
/// band, each a "Physical Surface" named after its material. Physical curves on the outside:
/// "base"; "left" and "right" (or, with a water table, "left_below_water" and
/// "left_above_water", split at the water level there, and the same on the right); "surface"
/// (or "surface_below_water", where the water table is at or above the ground, e.g. a pond bed,
/// and "surface_above_water"). Inside the domain the water table is the physical curve
/// "water_table". A seepage scene sets a fixed head on the "*_below_water" groups.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include "meshes/profile.h"

namespace geohazard::meshes {

/// The text of the `.geo` of a profile with target cell size mesh_size [m]; source names the
/// CSV in its header comment; surface_algorithm sets gmsh's Mesh.Algorithm of single surfaces
/// (by surface number; mesh_profile sets it where the default folds cells).
std::string profile_geo(const Profile& profile, double mesh_size, const std::string& source,
                        const std::map<int, int>& surface_algorithm = {});

/// Options of `geohazard mesh`.
struct ProfileMeshOptions {
  std::string output;      ///< the `.geo` to write; default: the CSV's path with `.geo`
  double mesh_size = 0;    ///< target cell size [m]; overrides the CSV's mesh_size when > 0
  bool overwrite = false;  ///< replace an existing `.geo` / `.msh`
};

/// What `geohazard mesh` wrote.
struct ProfileMeshSummary {
  std::string profile;      ///< profile name
  std::string geo;          ///< the `.geo` written
  std::string msh;          ///< the `.msh` written beside it
  double mesh_size = 0;     ///< the cell size used [m]
  std::size_t n_cells = 0;  ///< quadrilaterals
  /// Recombination left triangles, so every cell was split into four (as read_gmsh does).
  bool subdivided = false;
  std::map<std::string, std::size_t> material_cells;  ///< cells per physical surface
  std::map<std::string, double> material_area;        ///< area per physical surface [m^2]
  std::vector<std::string> boundaries;                ///< physical curves on the outer boundary
  std::vector<std::string> interfaces;                ///< physical curves inside the domain
};

/// Throws InputError when a profile meshed at mesh_size [m] could not fit in this machine's
/// memory (estimated from the profile's area before gmsh starts).
void check_mesh_memory(const Profile& profile, double mesh_size);

/// Reads the profile CSV, writes the `.geo` and its quadrilateral `.msh` (through temporary
/// names, renamed once both are complete) and reads the `.msh` back with read_gmsh. Throws
/// core::InputError for a bad CSV (naming the line), a missing mesh size, an output that is not
/// `.geo`, a missing output folder, and an existing `.geo` or `.msh` without overwrite.
ProfileMeshSummary mesh_profile(const std::string& csv, const ProfileMeshOptions& options);

/// The lines `geohazard mesh` prints: paths, cell count, groups.
std::string describe(const ProfileMeshSummary& summary);

}  // namespace geohazard::meshes
