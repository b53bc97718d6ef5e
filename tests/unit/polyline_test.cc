// 2D polylines (sph/polyline.h): checks of the input, the closest point and its side, the
// polygon test on shared edges, the wall layers on a tank corner, an incline and a circle, and
// the wall images and mirrors.
#include "sph/polyline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

using namespace geohazard::sph;

namespace {
constexpr double pi = 3.14159265358979323846;

/// Smallest distance between two points of the set, and the largest over all points of the
/// distance to their nearest neighbour (the widest gap).
std::pair<double, double> spacing(const std::vector<Point2>& p) {
  double smallest = 1e300, widest = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double nearest = 1e300;
    for (std::size_t j = 0; j < p.size(); ++j)
      if (j != i) nearest = std::min(nearest, std::hypot(p[i][0] - p[j][0], p[i][1] - p[j][1]));
    smallest = std::min(smallest, nearest);
    widest = std::max(widest, nearest);
  }
  return {smallest, widest};
}

std::vector<double> circle_arc(double cx, double cz, double r, double a0, double a1, int n) {
  std::vector<double> c;
  for (int k = 0; k <= n; ++k) {
    const double a = a0 + (a1 - a0) * k / n;
    c.push_back(cx + r * std::cos(a));
    c.push_back(cz + r * std::sin(a));
  }
  return c;
}
}  // namespace

TEST(Polyline, RejectsBadInputWithTheReason) {
  auto message = [](const std::vector<double>& c) {
    try {
      make_polyline(c);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(message({0, 0, 1}).find("pairs"), std::string::npos);
  EXPECT_NE(message({0, 0}).find("at least 2"), std::string::npos);
  EXPECT_NE(message({0, 0, 1, 0, 0, 0}).find("at least 3"), std::string::npos);
  EXPECT_NE(message({0, 0, 1, 0, 1, 0, 2, 0}).find("zero length"), std::string::npos);
  // A bow tie crosses itself; a line folding back onto itself too.
  EXPECT_NE(message({0, 0, 1, 1, 1, 0, 0, 1, 0, 0}).find("crosses itself"), std::string::npos);
  EXPECT_NE(message({0, 0, 2, 0, 1, 0}).find("fold back"), std::string::npos);
  EXPECT_NE(message({0, 0, 2, 0, 2, 1, 1, -1}).find("crosses itself"), std::string::npos);
  EXPECT_EQ(message({0, 0, 1, 0, 1, 1, 0, 0}), "");
  EXPECT_TRUE(make_polyline({0, 0, 1, 0, 1, 1, 0, 0}).closed);
  EXPECT_FALSE(make_polyline({0, 0, 1, 0, 1, 1}).closed);
}

TEST(Polyline, ClosestPointAndSideOfAGroundLine) {
  // A 30 degree incline rising to the right, then a horizontal crest.
  const double t = std::tan(30 * pi / 180);
  const Polyline g = make_polyline({0, 0, 2, 2 * t, 4, 2 * t});
  // Above the slope (fluid side) and below it (wall side), at distance 0.1 from it.
  const Point2 n{-std::sin(30 * pi / 180), std::cos(30 * pi / 180)};
  const Point2 on{1, t};
  const ClosestPoint a = closest_point(g, {on[0] + 0.1 * n[0], on[1] + 0.1 * n[1]});
  EXPECT_NEAR(a.signed_distance, 0.1, 1e-12);
  EXPECT_FALSE(a.at_vertex);
  EXPECT_NEAR(a.p[0], 1, 1e-12);
  const ClosestPoint b = closest_point(g, {on[0] - 0.1 * n[0], on[1] - 0.1 * n[1]});
  EXPECT_NEAR(b.signed_distance, -0.1, 1e-12);
  // Above the crest vertex: the vertex is the closest point, on the fluid side.
  const ClosestPoint c = closest_point(g, {2 - 0.01, 2 * t + 0.5});
  EXPECT_TRUE(c.at_vertex);
  EXPECT_EQ(c.vertex, 1);
  EXPECT_GT(c.signed_distance, 0);
  // Past the left open end the side is that of the first segment's line.
  EXPECT_LT(closest_point(g, {-0.5, -0.4}).signed_distance, 0);
  EXPECT_GT(closest_point(g, {-0.5, -0.2}).signed_distance, 0);
}

TEST(Polyline, PointsOnSharedEdgesBelongToExactlyOnePolygon) {
  // Four polygons tile the square [0, 1]^2 with a shared slanted edge, a shared vertical and a
  // shared horizontal one; the lattice points are chosen so that many fall on the edges.
  const std::vector<Polyline> tiles = {
      make_polyline({0, 0, 0.5, 0, 0.3, 0.5, 0, 0.5, 0, 0}),
      make_polyline({0.5, 0, 1, 0, 1, 0.5, 0.3, 0.5, 0.5, 0}),
      make_polyline({0, 0.5, 0.3, 0.5, 0.5, 0.5, 0.5, 1, 0, 1, 0, 0.5}),
      make_polyline({0.5, 0.5, 1, 0.5, 1, 1, 0.5, 1, 0.5, 0.5}),
  };
  const int n = 40;
  int counted = 0;
  for (int i = 1; i < n; ++i)
    for (int j = 1; j < n; ++j) {
      const Point2 x{double(i) / n, double(j) / n};
      int owners = 0;
      for (const auto& p : tiles) owners += inside(p, x);
      EXPECT_EQ(owners, 1) << "at (" << x[0] << ", " << x[1] << ")";
      ++counted;
    }
  EXPECT_EQ(counted, (n - 1) * (n - 1));
  // A point on the shared vertical edge x = 0.5 (z in (0.5, 1)) belongs to the polygon on its
  // right, one on the shared horizontal edge z = 0.5 to the polygon above.
  EXPECT_TRUE(inside(tiles[3], {0.5, 0.75}));
  EXPECT_FALSE(inside(tiles[2], {0.5, 0.75}));
  EXPECT_TRUE(inside(tiles[3], {0.75, 0.5}));
  EXPECT_FALSE(inside(tiles[1], {0.75, 0.5}));
}

TEST(Polyline, WallLayersOfATankCornerAreTheLattice) {
  // The left, bottom and right faces of a 0.4 x 0.3 tank as one open line, run so that the
  // tank lies on its left: the layers must be the lattice points (i + 1/2) dp outside it.
  const double dp = 0.02;
  const int L = 3;
  const Polyline tank = make_polyline({0, 0.3, 0, 0, 0.4, 0, 0.4, 0.3});
  const std::vector<Point2> walls = wall_particles(tank, dp, L);
  std::set<std::pair<long, long>> lattice;
  for (const auto& p : walls) {
    const double i = p[0] / dp - 0.5, j = p[1] / dp - 0.5;
    ASSERT_NEAR(i, std::round(i), 1e-9) << p[0] << " " << p[1];
    ASSERT_NEAR(j, std::round(j), 1e-9) << p[0] << " " << p[1];
    EXPECT_TRUE(lattice.emplace(std::lround(i), std::lround(j)).second) << "doubled particle";
  }
  std::set<std::pair<long, long>> expected;
  for (long j = -L; j < 15; ++j)
    for (long i = -L; i < 20 + L; ++i)
      if (i < 0 || i >= 20 || j < 0) expected.emplace(i, j);
  EXPECT_EQ(lattice, expected);
}

TEST(Polyline, WallLayersOfAnInclineAndACurveAreEvenlySpaced) {
  const double dp = 0.01;
  const int L = 3;
  // A 30 degree incline between two horizontal stretches (a concave and a convex turn).
  const double t = std::tan(30 * pi / 180);
  const Polyline incline = make_polyline({0, 0, 0.3, 0, 0.6, 0.3 * t, 0.9, 0.3 * t});
  // A concave circular ground (a bowl of radius 0.5 m, 60 segments).
  const Polyline bowl = make_polyline(circle_arc(0.5, 0.5, 0.5, pi, 2 * pi, 60));
  for (const Polyline* line : {&incline, &bowl}) {
    const std::vector<Point2> walls = wall_particles(*line, dp, L);
    const auto [smallest, widest] = spacing(walls);
    // No two particles closer than 0.6 dp, and none without a neighbour within 1.2 dp.
    EXPECT_GT(smallest, 0.6 * dp);
    EXPECT_LT(widest, 1.2 * dp);
    // Every particle lies behind the line, within the band of the L layers.
    for (const auto& p : walls) {
      const ClosestPoint c = closest_point(*line, p);
      EXPECT_LT(c.signed_distance, -0.45 * dp);
      EXPECT_GT(c.signed_distance, -(L + 0.05) * dp);
    }
    // About one particle per dp of line length and layer.
    double length = 0;
    for (std::size_t s = 0; s < line->n_segments(); ++s)
      length += std::hypot(line->end(s)[0] - line->start(s)[0], line->end(s)[1] - line->start(s)[1]);
    EXPECT_NEAR(double(walls.size()) / (L * length / dp), 1.0, 0.05);
  }
}

TEST(Polyline, AClosedObstacleAndAThinSpikeAreHandled) {
  const double dp = 0.01;
  // A clockwise square: an obstacle whose wall fills its inside.
  const Polyline box = make_polyline({0, 0, 0, 0.2, 0.2, 0.2, 0.2, 0, 0, 0});
  for (const auto& p : wall_particles(box, dp, 3)) {
    EXPECT_TRUE(p[0] > 0 && p[0] < 0.2 && p[1] > 0 && p[1] < 0.2);
    EXPECT_LT(closest_point(box, p).signed_distance, 0);
  }
  // A spike narrower than the wall band behind it: the offset curves of its sides cross.
  const Polyline spike = make_polyline({0, 0, 0.5, 0, 0.505, 0.3, 0.51, 0, 1, 0});
  EXPECT_THROW(wall_particles(spike, dp, 3), std::invalid_argument);
}

TEST(Polyline, WallImagesMirrorInTheLineAndThroughCorners) {
  const double t = std::tan(30 * pi / 180);
  const Polyline g = make_polyline({0, 0, 2, 2 * t, 4, 2 * t});
  const Point2 n{-std::sin(30 * pi / 180), std::cos(30 * pi / 180)};
  const Point2 x{1 - 0.015 * n[0], t - 0.015 * n[1]};
  const WallImage w = wall_image(g, x);
  EXPECT_NEAR(w.image[0], 1 + 0.015 * n[0], 1e-12);
  EXPECT_NEAR(w.image[1], t + 0.015 * n[1], 1e-12);
  // The mirror reverses the normal and keeps the tangent.
  const auto& M = w.mirror;
  auto apply = [&](const Point2& v) {
    return Point2{M[0] * v[0] + M[2] * v[1], M[2] * v[0] + M[1] * v[1]};
  };
  const Point2 mn = apply(n), mt = apply({n[1], -n[0]});
  EXPECT_NEAR(mn[0], -n[0], 1e-12);
  EXPECT_NEAR(mn[1], -n[1], 1e-12);
  EXPECT_NEAR(mt[0], n[1], 1e-12);
  EXPECT_NEAR(mt[1], -n[0], 1e-12);
  // Behind the corner of a tank (a 90 degree turn) the image is the point reflection.
  const Polyline tank = make_polyline({0, 1, 0, 0, 1, 0, 1, 1});
  const WallImage c = wall_image(tank, {-0.01, -0.02});
  EXPECT_NEAR(c.image[0], 0.01, 1e-15);
  EXPECT_NEAR(c.image[1], 0.02, 1e-15);
  EXPECT_EQ(c.mirror, (std::array<double, 3>{-1, -1, 0}));
}

TEST(Polyline, EveryWallParticleIsTheMirrorOfItsImage) {
  // A ground line with two open ends, a corner and a concave bend in 10 degree steps. Each
  // wall particle's image mirrored through the surface point p = (x + image) / 2 is the
  // particle itself, behind the smooth vertices too (where x - p need not lie along their
  // mean normal), so no two wall particles stand for one reflected point.
  std::vector<double> xy = {-1, 1, 0, 0};
  for (int k = 1; k <= 6; ++k) {
    const double a = (-90 + 10 * k) * pi / 180;
    xy.push_back(1 + std::cos(a));
    xy.push_back(1 + std::sin(a));
  }
  const Polyline line = make_polyline(xy);
  const double dp = 0.05;
  int off_normal = 0;
  for (const Point2& x : wall_particles(line, dp, 3)) {
    const WallImage w = wall_image(line, x);
    const Point2 p{0.5 * (x[0] + w.image[0]), 0.5 * (x[1] + w.image[1])};
    const Point2 v{w.image[0] - p[0], w.image[1] - p[1]};
    const auto& M = w.mirror;
    EXPECT_NEAR(p[0] + M[0] * v[0] + M[2] * v[1], x[0], 1e-12);
    EXPECT_NEAR(p[1] + M[2] * v[0] + M[1] * v[1], x[1], 1e-12);
    // The reflection across the vertex's mean normal would miss the particle here.
    const ClosestPoint c = closest_point(line, x);
    const double along = std::abs(c.normal[1] * v[0] - c.normal[0] * v[1]);
    off_normal += c.at_vertex && along > 1e-6;
  }
  EXPECT_GT(off_normal, 0);
}
