#pragma once
/// 2D polylines of a scene: ground and walls of any shape, and polygons that particle sources
/// fill. A polyline runs through its points in order; it is closed when its last point repeats
/// the first. The wall of a wall line lies on the right of the direction of travel, the fluid
/// side on its left (a ground line runs from left to right; a closed line run counterclockwise
/// holds the fluid inside).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace geohazard::sph {

using Point2 = std::array<double, 2>;  ///< (x, z) [m]

struct Polyline {
  std::vector<Point2> points;  ///< vertices; a closed polyline does not repeat its first point
  bool closed = false;

  std::size_t n_segments() const { return closed ? points.size() : points.size() - 1; }
  const Point2& start(std::size_t s) const { return points[s]; }
  const Point2& end(std::size_t s) const { return points[(s + 1) % points.size()]; }
};

/// A polyline from x0,z0,x1,z1,...; closed when the last point equals the first. Throws
/// std::invalid_argument (the caller names the key) on an odd count, fewer than two points
/// (three for a closed one), a zero-length segment or a polyline that crosses itself.
Polyline make_polyline(const std::vector<double>& coordinates);

/// The point of the polyline closest to x, and which side of it x lies on.
struct ClosestPoint {
  Point2 p{};               ///< closest point [m]
  double distance = 0;      ///< |x - p| [m]
  double signed_distance = 0;  ///< positive on the fluid (left) side [m]
  bool at_vertex = false;   ///< p is a vertex (a corner or an open end), not inside a segment
  long vertex = -1;         ///< index of that vertex, -1 inside a segment
  Point2 normal{};          ///< unit left normal of the segment of p (at a vertex: of the mean
                            ///< direction of its segments) [-]
};
ClosestPoint closest_point(const Polyline& line, const Point2& x);
/// The same over the given segments only (indices into the line; at least one): exact when
/// they hold every segment within the distance of x to the line.
ClosestPoint closest_point(const Polyline& line, const Point2& x, const std::uint32_t* segments,
                           std::size_t count);

/// True when x lies inside the closed polygon. A point on an edge shared by two polygons (the
/// same two vertices in both) is inside exactly one of them: the edge predicate is evaluated
/// from the edge's lower end, whichever way round the polygon runs, so both polygons compute
/// the same value; the point belongs to the polygon on its right (+x), or above a horizontal edge.
bool inside(const Polyline& polygon, const Point2& x);

/// Positions of the wall particles of a wall line: `layers` layers on the offset curves at
/// distances (k + 1/2) dp behind it (right side), each resampled at about dp along its arc
/// length (docs/design.md, "Polyline walls"). Throws std::invalid_argument when an offset
/// segment vanishes (a feature of the line smaller than the wall band).
std::vector<Point2> wall_particles(const Polyline& line, double dp, int layers);

/// The image of a wall particle at x and its mirror: image = 2 p - x with p the closest point
/// of the line; mirror (xx, zz, xz) = I - 2 n n^T inside a segment, -I at a corner, and
/// I - 2 e e^T with e = (x - p) / |x - p| at a smooth vertex or an open end. In every case the
/// mirror takes the image back to the particle: p + M (image - p) = x.
struct WallImage {
  Point2 image{};
  std::array<double, 3> mirror{{1, 1, 0}};  ///< symmetric 2x2: xx, zz, xz [-]
  double distance = 0;  ///< distance to the line [m]
};
WallImage wall_image(const Polyline& line, const Point2& x);

}  // namespace geohazard::sph
