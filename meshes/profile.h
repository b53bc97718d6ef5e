#pragma once
/// A surveyed cross-section (profile CSV): the ground surface, the layer interfaces below it and
/// an optional water table, read and checked line by line. meshes/profile_mesh.h turns it into a
/// gmsh `.geo` and meshes it. Free of deal.II and gmsh headers.
///
/// The format (docs/design.md, "Meshes: survey profiles and reference sites"):
///
///     # name = ghazipur_like        profile name (default: the file name without extension)
///     # mesh_size = 5               target cell size [m] (required unless given by --size)
///     # base = -15                  elevation of the bottom of the model [m] (required)
///     # left = 0                    left extent [m] (default: first x of the ground surface)
///     # right = 415                 right extent [m] (default: last x of the ground surface)
///     # below.surface = waste       material right below the ground surface (required)
///     # below.foundation = foundation   material below the interface "foundation"
///     polyline,x,z
///     surface,0,0
///     surface,50,0
///     ...
///     foundation,0,0
///     foundation,415,0
///     water_table,0,-3
///     water_table,415,-3
///
/// Lines that start with `#` and hold `=` are header keys; other `#` lines and blank lines are
/// comments. The first other line is the column line `polyline,x,z`; every following line is
/// one point. `surface` is the ground surface (required), `water_table` the water table or
/// leachate level (optional, it may cross the interfaces), every other name a layer interface
/// that needs a `below.NAME` key. The points of a polyline go left to right (x strictly
/// increasing) and it has at least 2 points; each polyline is extended horizontally to the left
/// and right extent and cut there. Interfaces may touch each other and the ground surface (a
/// layer may pinch out) but not cross them, nor go below the base. Coordinates are in metres,
/// z upwards.

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace geohazard::meshes {

/// One polyline of a profile.
struct ProfilePolyline {
  std::string name;
  std::vector<std::array<double, 2>> points;  ///< x, z [m], x strictly increasing
  std::vector<int> lines;                     ///< CSV line of each point

  /// z [m] at x, linear between points, horizontal beyond the first and last.
  double z(double x) const;
  /// CSV line of the point that starts the segment holding x (first or last point outside).
  int line_at(double x) const;
};

/// A checked profile.
struct Profile {
  std::string file;         ///< the CSV it was read from
  std::string name;         ///< profile name
  double mesh_size = 0;     ///< target cell size [m]; 0 when the CSV gives none
  double base = 0;          ///< elevation of the model's bottom [m]
  double left = 0;          ///< left extent [m]
  double right = 0;         ///< right extent [m]
  ProfilePolyline surface;  ///< the ground surface
  /// Layer interfaces, ordered from the top (the one right below the ground surface) down.
  std::vector<ProfilePolyline> interfaces;
  std::optional<ProfilePolyline> water_table;  ///< water table or leachate level
  /// Material right below each of "surface" and the interfaces, by polyline name.
  std::map<std::string, std::string> material_below;
  int n_lines = 0;  ///< lines in the file

  /// Material names from the top down (each once).
  std::vector<std::string> materials() const;
};

/// Reads and checks a profile CSV. Throws core::InputError "FILE: line N: ..." for an empty
/// file, an unknown or repeated header key, a missing or wrong column line, a row with missing
/// columns, a non-numeric value, a polyline with fewer than 2 points or with x not increasing,
/// a missing ground surface, an interface without material, an interface that crosses another
/// or the ground surface or lies below the base, and a ground surface at or below the base.
Profile read_profile(const std::string& file);

}  // namespace geohazard::meshes
