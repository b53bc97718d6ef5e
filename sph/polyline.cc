#include "sph/polyline.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace geohazard::sph {

namespace {
constexpr double degree = M_PI / 180.0;
/// Turns above this angle are corners: the resampling puts a particle on them.
constexpr double sharp_turn = 20 * degree;
/// Concave turns up to this angle are closed by a miter, larger ones by an arc.
constexpr double miter_limit = 90 * degree + 1e-9;
/// A vertex turning by more than this mirrors its wall particles through the point (-I).
constexpr double corner_turn = 45 * degree;

Point2 operator-(const Point2& a, const Point2& b) { return {a[0] - b[0], a[1] - b[1]}; }
Point2 operator+(const Point2& a, const Point2& b) { return {a[0] + b[0], a[1] + b[1]}; }
Point2 operator*(double s, const Point2& a) { return {s * a[0], s * a[1]}; }
double dot(const Point2& a, const Point2& b) { return a[0] * b[0] + a[1] * b[1]; }
double cross(const Point2& a, const Point2& b) { return a[0] * b[1] - a[1] * b[0]; }
double norm(const Point2& a) { return std::sqrt(dot(a, a)); }
Point2 left_normal(const Point2& u) { return {-u[1], u[0]}; }

Point2 unit(const Point2& a) {
  const double l = norm(a);
  return {a[0] / l, a[1] / l};
}

/// Do the closed segments [a, b] and [c, d] share a point?
bool segments_touch(const Point2& a, const Point2& b, const Point2& c, const Point2& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  if (((d1 > 0 && d2 < 0) || (d1 < 0 && d2 > 0)) && ((d3 > 0 && d4 < 0) || (d3 < 0 && d4 > 0)))
    return true;
  auto on = [](const Point2& p, const Point2& q, const Point2& r, double o) {
    return o == 0 && std::min(p[0], q[0]) <= r[0] && r[0] <= std::max(p[0], q[0]) &&
           std::min(p[1], q[1]) <= r[1] && r[1] <= std::max(p[1], q[1]);
  };
  return on(a, b, c, d1) || on(a, b, d, d2) || on(c, d, a, d3) || on(c, d, b, d4);
}

/// Signed turn from direction u to direction w [rad], positive counterclockwise (to the left).
double turn(const Point2& u, const Point2& w) { return std::atan2(cross(u, w), dot(u, w)); }

/// A vertex of an offset curve and whether the resampling must put a particle on it.
struct CurvePoint {
  Point2 x;
  bool sharp;
};
}  // namespace

Polyline make_polyline(const std::vector<double>& c) {
  if (c.size() % 2 != 0)
    throw std::invalid_argument("a polyline needs pairs of coordinates x, z; got " +
                                std::to_string(c.size()) + " numbers");
  Polyline line;
  for (std::size_t k = 0; k + 1 < c.size(); k += 2) line.points.push_back({c[k], c[k + 1]});
  if (line.points.size() >= 2 && line.points.front() == line.points.back()) {
    line.closed = true;
    line.points.pop_back();
  }
  const std::size_t need = line.closed ? 3 : 2;
  if (line.points.size() < need) {
    std::ostringstream m;
    m << "a" << (line.closed ? " closed" : "n open") << " polyline needs at least " << need
      << " distinct points";
    throw std::invalid_argument(m.str());
  }
  const std::size_t ns = line.n_segments();
  for (std::size_t s = 0; s < ns; ++s)
    if (line.start(s) == line.end(s))
      throw std::invalid_argument("point " + std::to_string(s + 2) + " repeats point " +
                                  std::to_string(s + 1) + " (a segment of zero length)");
  // Self-crossing: every pair of segments that are not neighbours must not touch, and
  // neighbours must not fold back onto each other.
  for (std::size_t s = 0; s < ns; ++s)
    for (std::size_t t = s + 1; t < ns; ++t) {
      const bool neighbours = t == s + 1 || (line.closed && s == 0 && t == ns - 1);
      if (neighbours) {
        const Point2 u = line.end(s) - line.start(s), w = line.end(t) - line.start(t);
        if (cross(u, w) == 0 && dot(u, w) < 0)
          throw std::invalid_argument("segments " + std::to_string(s + 1) + " and " +
                                      std::to_string(t + 1) + " fold back onto each other");
        continue;
      }
      if (segments_touch(line.start(s), line.end(s), line.start(t), line.end(t))) {
        std::ostringstream m;
        m << "the polyline crosses itself: segment " << s + 1 << " (from (" << line.start(s)[0]
          << ", " << line.start(s)[1] << ")) meets segment " << t + 1 << " (from ("
          << line.start(t)[0] << ", " << line.start(t)[1] << "))";
        throw std::invalid_argument(m.str());
      }
    }
  return line;
}

namespace {
/// The closest point of the line to x over the segments for_each_segment visits (it calls its
/// argument with each segment index); the vertex rule takes the neighbours from the line.
template <class Segments>
ClosestPoint closest_over(const Polyline& line, const Point2& x, Segments&& for_each_segment) {
  const std::size_t nv = line.points.size();
  double best = 1e300;
  std::size_t best_s = 0;
  double best_t = 0;
  for_each_segment([&](std::size_t s) {
    const Point2 a = line.start(s), ab = line.end(s) - a;
    const double t = std::clamp(dot(x - a, ab) / dot(ab, ab), 0.0, 1.0);
    const Point2 q = a + t * ab;
    const double d2 = dot(x - q, x - q);
    if (d2 < best) {
      best = d2;
      best_s = s;
      best_t = t;
    }
  });
  ClosestPoint c;
  const Point2 a = line.start(best_s), ab = line.end(best_s) - a;
  c.p = a + best_t * ab;
  c.distance = std::sqrt(best);
  c.normal = left_normal(unit(ab));
  // At a vertex joining two segments the side follows the mean of their normals (the region of
  // points closest to a vertex lies between the two normals).
  const bool at_start = best_t == 0.0, at_end = best_t == 1.0;
  if (at_start || at_end) {
    c.at_vertex = true;
    const std::size_t v = at_start ? best_s : (best_s + 1) % nv;
    c.vertex = static_cast<long>(v);
    c.p = line.points[v];
    const bool joined = line.closed || (v > 0 && v + 1 < nv);
    if (joined) {
      const std::size_t in = (v + nv - 1) % nv, out = v % nv;
      const Point2 n_in = left_normal(unit(line.end(in) - line.start(in)));
      const Point2 n_out = left_normal(unit(line.end(out) - line.start(out)));
      const Point2 sum = n_in + n_out;
      if (norm(sum) > 1e-12) c.normal = unit(sum);
    }
  }
  const double side = dot(x - c.p, c.normal);
  c.signed_distance = side < 0 ? -c.distance : c.distance;
  return c;
}
}  // namespace

ClosestPoint closest_point(const Polyline& line, const Point2& x) {
  return closest_over(line, x, [&](auto&& visit) {
    for (std::size_t s = 0; s < line.n_segments(); ++s) visit(s);
  });
}

ClosestPoint closest_point(const Polyline& line, const Point2& x, const std::uint32_t* segments,
                           std::size_t count) {
  return closest_over(line, x, [&](auto&& visit) {
    for (std::size_t k = 0; k < count; ++k) visit(segments[k]);
  });
}

bool inside(const Polyline& polygon, const Point2& x) {
  bool in = false;
  const std::size_t ns = polygon.n_segments();
  for (std::size_t s = 0; s < ns; ++s) {
    const Point2& a = polygon.start(s);
    const Point2& b = polygon.end(s);
    const Point2& lo = a[1] <= b[1] ? a : b;
    const Point2& hi = a[1] <= b[1] ? b : a;
    if (lo[1] == hi[1] || x[1] < lo[1] || x[1] >= hi[1]) continue;
    // x strictly left of the upward edge: the ray from x towards +x crosses it.
    if ((hi[0] - lo[0]) * (x[1] - lo[1]) - (hi[1] - lo[1]) * (x[0] - lo[0]) > 0) in = !in;
  }
  return in;
}

namespace {
/// The offset curve of a line at distance d on its right, with its sharp vertices.
std::vector<CurvePoint> offset_curve(const Polyline& line, double d) {
  const std::size_t ns = line.n_segments(), nv = line.points.size();
  std::vector<Point2> u(ns), n(ns);
  std::vector<double> len(ns);
  for (std::size_t s = 0; s < ns; ++s) {
    const Point2 ab = line.end(s) - line.start(s);
    len[s] = norm(ab);
    u[s] = (1.0 / len[s]) * ab;
    n[s] = left_normal(u[s]);
  }
  // Along each offset segment, from its start A_s = a - d n_s: where it begins and ends after
  // the joins with its neighbours (as arc-length parameters), and the join points.
  std::vector<double> t0(ns, 0.0), t1(len);
  std::vector<std::vector<CurvePoint>> join(nv);  // points of the join at vertex v
  const std::size_t first = line.closed ? 0 : 1, last = line.closed ? nv : nv - 1;
  for (std::size_t v = first; v < last; ++v) {
    const std::size_t i = (v + ns - 1) % ns, j = v % ns;
    const Point2 P = line.points[v];
    const double theta = turn(u[i], u[j]);
    const bool sharp = std::abs(theta) > sharp_turn;
    if (std::abs(theta) < 1e-12) {
      join[v].push_back({P - d * n[j], false});
      continue;
    }
    if (theta < 0 || theta <= miter_limit) {
      // The two offset lines meet at P - d (n_i + n_j) / (1 + u_i . u_j): inside both segments
      // for a convex turn (they overlap there), beyond both for a concave one (a miter).
      const Point2 X = P - (d / (1.0 + dot(u[i], u[j]))) * (n[i] + n[j]);
      t1[i] = dot(X - (line.start(i) - d * n[i]), u[i]);
      t0[j] = dot(X - (line.start(j) - d * n[j]), u[j]);
      join[v].push_back({X, sharp});
    } else {
      // A concave turn beyond the miter limit: an arc of radius d around the vertex, tangent to
      // both offset segments, in steps of at most 10 degrees.
      const int m = static_cast<int>(std::ceil(theta / (10 * degree)));
      const Point2 r0 = -1.0 * n[i];
      for (int q = 0; q <= m; ++q) {
        const double a = theta * q / m, c = std::cos(a), s = std::sin(a);
        join[v].push_back({P + d * Point2{c * r0[0] - s * r0[1], s * r0[0] + c * r0[1]}, false});
      }
    }
  }
  std::vector<CurvePoint> curve;
  for (std::size_t s = 0; s < ns; ++s) {
    if (t1[s] - t0[s] < -1e-9 * d) {
      std::ostringstream m;
      m << "segment " << s + 1 << " is too short for a wall band of " << d
        << " m behind it: the offset curves of its neighbours cross (make the feature "
           "larger than the wall layers, or smooth the line)";
      throw std::invalid_argument(m.str());
    }
    if (!line.closed && s == 0) curve.push_back({line.start(0) - d * n[0], false});
    const std::size_t v_end = (s + 1) % nv;
    const bool end_open = !line.closed && s + 1 == ns;
    if (end_open)
      curve.push_back({line.end(s) - d * n[s], false});
    else
      curve.insert(curve.end(), join[v_end].begin(), join[v_end].end());
  }
  return curve;
}

/// Arc-length positions of the particles on one piece of a curve between s0 and s1 [m].
void resample_piece(double s0, double s1, bool sharp0, bool sharp1, double dp,
                    std::vector<double>& out) {
  const double L = s1 - s0, tol = 1e-9 * dp;
  if (sharp0 && sharp1) {
    const long n = std::max(1L, std::lround(L / dp));
    for (long q = 0; q < n; ++q) out.push_back(s0 + L * q / n);
  } else if (sharp0) {
    for (long q = 0; q * dp <= L + tol; ++q) out.push_back(s0 + q * dp);
  } else if (sharp1) {
    const long n = static_cast<long>(std::floor((L + tol) / dp));
    for (long q = n; q >= 1; --q) out.push_back(s1 - q * dp);
  } else {
    const long n = std::max(1L, std::lround(L / dp));
    for (long q = 0; q < n; ++q) out.push_back(s0 + L * (q + 0.5) / n);
  }
}
}  // namespace

std::vector<Point2> wall_particles(const Polyline& line, double dp, int layers) {
  std::vector<Point2> out;
  for (int k = 0; k < layers; ++k) {
    const std::vector<CurvePoint> curve = offset_curve(line, (k + 0.5) * dp);
    const std::size_t nc = curve.size();
    // Arc length at each curve vertex; a closed curve returns to its first vertex.
    const std::size_t n_edges = line.closed ? nc : nc - 1;
    std::vector<double> s(n_edges + 1, 0.0);
    for (std::size_t e = 0; e < n_edges; ++e)
      s[e + 1] = s[e] + norm(curve[(e + 1) % nc].x - curve[e].x);
    std::vector<std::size_t> sharp;
    for (std::size_t v = 0; v < nc; ++v)
      if (curve[v].sharp) sharp.push_back(v);
    std::vector<double> at;
    if (!line.closed) {
      double s_prev = 0;
      bool sharp_prev = false;
      for (const std::size_t v : sharp) {
        resample_piece(s_prev, s[v], sharp_prev, true, dp, at);
        s_prev = s[v];
        sharp_prev = true;
      }
      resample_piece(s_prev, s[n_edges], sharp_prev, false, dp, at);
    } else if (sharp.empty()) {
      const long n = std::max(3L, std::lround(s[n_edges] / dp));
      for (long q = 0; q < n; ++q) at.push_back(s[n_edges] * q / n);
    } else {
      for (std::size_t k2 = 0; k2 < sharp.size(); ++k2) {
        const double a = s[sharp[k2]];
        const double b = k2 + 1 < sharp.size() ? s[sharp[k2 + 1]] : s[n_edges] + s[sharp[0]];
        resample_piece(a, b, true, true, dp, at);
      }
    }
    // Positions on the curve; arc lengths past the end of a closed curve wrap around.
    std::size_t e = 0;
    std::vector<double> sorted;
    for (double a : at) sorted.push_back(line.closed && a >= s[n_edges] ? a - s[n_edges] : a);
    std::sort(sorted.begin(), sorted.end());
    for (const double a : sorted) {
      while (e + 1 < n_edges && s[e + 1] <= a) ++e;
      const Point2 p = curve[e].x, q = curve[(e + 1) % nc].x;
      const double l = s[e + 1] - s[e];
      const double f = l > 0 ? std::clamp((a - s[e]) / l, 0.0, 1.0) : 0.0;
      out.push_back(p + f * (q - p));
    }
  }
  return out;
}

WallImage wall_image(const Polyline& line, const Point2& x) {
  const ClosestPoint c = closest_point(line, x);
  WallImage w;
  w.image = 2.0 * c.p - x;
  w.distance = c.distance;
  // A vertex joining two segments that turn by more than corner_turn is a corner.
  bool corner = false;
  const std::size_t nv = line.points.size();
  if (c.vertex >= 0 && (line.closed || (c.vertex > 0 && c.vertex + 1 < static_cast<long>(nv)))) {
    const std::size_t v = static_cast<std::size_t>(c.vertex), in = (v + nv - 1) % nv;
    const Point2 u_in = line.end(in) - line.start(in), u_out = line.end(v % nv) - line.points[v];
    corner = std::abs(turn(u_in, u_out)) > corner_turn;
  }
  if (corner) {
    w.mirror = {-1, -1, 0};
  } else {
    // Inside a segment x - p lies along the segment's normal. At a smooth vertex or an open
    // end it need not (behind an open end it may lie along the line): the mirror then reflects
    // across the direction of x - p, so that it takes the image back to the particle,
    // p + M (image - p) = x, as everywhere else. (A reflection across the segment's normal
    // there put the pore flow's ghost of a wall particle beyond the toe of Charny's dam onto
    // that of the particle beside the end: two ghosts of one soil particle at one place.)
    Point2 n = c.normal;
    if (c.at_vertex && c.distance > 1e-12) n = (1.0 / c.distance) * (x - c.p);
    w.mirror = {1 - 2 * n[0] * n[0], 1 - 2 * n[1] * n[1], -2 * n[0] * n[1]};
  }
  return w;
}

}  // namespace geohazard::sph
