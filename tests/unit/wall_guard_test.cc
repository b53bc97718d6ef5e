// The wall surface as a constraint (sph/wall_guard.h): a moving particle more than dp/4 behind
// a walled tank face or a wall line, within the wall band, is put back to dp/4 behind the
// surface with its velocity into the wall taken away; particles on the fluid side, less than
// dp/4 behind, past open faces and open line ends, or deeper than the band are left alone.
// The projection is checked against the closest point computed over the whole line,
// independently of the guard's cells of candidate segments.
#include "sph/wall_guard.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "sph/particles.h"

using namespace geohazard::sph;

namespace {
constexpr double pi = 3.14159265358979323846;

/// A set of moving particles at the given positions with the given velocities (2D).
ParticleSet moving(const std::vector<Point2>& x, const std::vector<Point2>& v) {
  ParticleSet ps(2);
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double xi[2] = {x[i][0], x[i][1]};
    ps.add(xi, Kind::fluid, 0, 1.0, 1000.0);
    for (int d = 0; d < 2; ++d) ps.data(Field::velocity)[2 * i + d] = v[i][d];
  }
  ps.set_n_active(x.size());
  return ps;
}

Point2 at(const ParticleSet& ps, Field f, std::size_t i) {
  return {ps.data(f)[2 * i], ps.data(f)[2 * i + 1]};
}

/// A 2 m x 1 m tank walled left and at the bottom, open on the right and at the top.
TankGeometry open_tank() {
  TankGeometry g;
  g.dim = 2;
  g.tank.lower = {0, 0, 0};
  g.tank.upper = {2, 1, 0};
  g.walled = {true, false, true, false, false, false};
  g.wall_layers = 3;
  return g;
}
}  // namespace

TEST(WallGuard, PutsParticlesBehindTankFacesBackOntoThemAndLeavesTheRest) {
  const double dp = 0.1;
  const TankGeometry g = open_tank();
  const WallGuard guard(g, dp);
  const double depth = 0.25 * dp;
  ParticleSet ps =
      moving({{1.0, -0.05},    // behind the bottom, moving down and sideways
              {-0.04, -0.05},  // behind the left face and the bottom (the corner)
              {0.5, -0.04},    // behind the bottom, already moving back out
              {2.05, -0.05},   // past the open right face, below the bottom's level
              {1.0, 0.02},     // inside the tank, moving down
              {1.0, -0.35},    // deeper than the band of 3 dp
              {1.0, -0.02}},   // behind the bottom by less than dp/4
             {{0.7, -1.5}, {-0.2, -0.3}, {0.1, 0.4}, {0.5, -1}, {0, -2}, {0, -1}, {0, -1}});
  EXPECT_EQ(guard.apply(ps), 3u);
  // Back to dp/4 behind the face, the tangential velocity kept, the normal one into the wall
  // removed.
  EXPECT_EQ(at(ps, Field::position, 0)[1], -depth);
  EXPECT_EQ(at(ps, Field::position, 0)[0], 1.0);
  EXPECT_EQ(at(ps, Field::velocity, 0)[0], 0.7);
  EXPECT_EQ(at(ps, Field::velocity, 0)[1], 0.0);
  // The corner: back from both faces, with both components into the walls removed.
  EXPECT_EQ(at(ps, Field::position, 1)[0], -depth);
  EXPECT_EQ(at(ps, Field::position, 1)[1], -depth);
  EXPECT_EQ(at(ps, Field::velocity, 1)[0], 0.0);
  EXPECT_EQ(at(ps, Field::velocity, 1)[1], 0.0);
  // Moving out already: only the position is corrected.
  EXPECT_EQ(at(ps, Field::position, 2)[1], -depth);
  EXPECT_EQ(at(ps, Field::velocity, 2)[1], 0.4);
  // The others untouched.
  EXPECT_EQ(at(ps, Field::position, 3)[1], -0.05);
  EXPECT_EQ(at(ps, Field::velocity, 3)[1], -1.0);
  EXPECT_EQ(at(ps, Field::position, 4)[1], 0.02);
  EXPECT_EQ(at(ps, Field::position, 5)[1], -0.35);
  EXPECT_EQ(at(ps, Field::position, 6)[1], -0.02);
  EXPECT_EQ(at(ps, Field::velocity, 6)[1], -1.0);
  // Wall particles are never moved.
  ParticleSet walls = moving({{1.0, -0.05}}, {{0, 0}});
  walls.kind()[0] = Kind::wall;
  EXPECT_EQ(guard.apply(walls), 0u);
  EXPECT_EQ(at(walls, Field::position, 0)[1], -0.05);
}

TEST(WallGuard, PutsParticlesBehindAnInclineBackOntoItWithTheirSlidingVelocity) {
  // A 30 degree ground line from (0, 0.2) up to (2 cos 30, 0.2 + 2 sin 30), in an unwalled tank.
  const double dp = 0.05, c = std::cos(pi / 6), s = std::sin(pi / 6);
  TankGeometry g;
  g.dim = 2;
  g.tank.upper = {3, 3, 0};
  g.wall_layers = 3;
  g.wall_lines.push_back(make_polyline({0, 0.2, 2 * c, 0.2 + 2 * s}));
  const WallGuard guard(g, dp);
  const Point2 t{c, s}, n{-s, c};  // along the line, and its fluid-side normal
  // At 1 m along the line: 0.04 m behind it, 0.2 m behind it (past the band of 0.15 m),
  // 0.04 m in front of it, 0.01 m behind it (less than dp/4); and 0.04 m behind the line's
  // extension past its open upper end.
  auto point = [&](double along, double off) {
    return Point2{along * t[0] + off * n[0], 0.2 + along * t[1] + off * n[1]};
  };
  const Point2 slide{2 * t[0] - 3 * n[0], 2 * t[1] - 3 * n[1]};  // 2 m/s down-slope, 3 into it
  ParticleSet ps =
      moving({point(1, -0.04), point(1, -0.2), point(1, 0.04), point(1, -0.01), point(2.1, -0.04)},
             {slide, slide, slide, slide, slide});
  EXPECT_EQ(guard.apply(ps), 1u);
  const Point2 x0 = at(ps, Field::position, 0), v0 = at(ps, Field::velocity, 0);
  const Point2 on = point(1, -0.25 * dp);
  EXPECT_NEAR(x0[0], on[0], 1e-12);
  EXPECT_NEAR(x0[1], on[1], 1e-12);
  EXPECT_NEAR(v0[0] * t[0] + v0[1] * t[1], 2.0, 1e-12);  // the slide along the line is kept
  EXPECT_NEAR(v0[0] * n[0] + v0[1] * n[1], 0.0, 1e-12);  // the motion into it is gone
  for (std::size_t i = 1; i < 5; ++i) {
    EXPECT_EQ(at(ps, Field::velocity, i)[0], slide[0]) << i;
  }
}

TEST(WallGuard, ACornerAndACurveProjectOntoTheirClosestPoints) {
  // A concave V (the fluid inside it, above the lines) with its vertex at (1, 0.5): a particle
  // straight behind the vertex goes to dp/4 below the vertex.
  const double dp = 0.05;
  TankGeometry g;
  g.dim = 2;
  g.tank.upper = {2, 2, 0};
  g.wall_layers = 3;
  g.wall_lines.push_back(make_polyline({0, 1.5, 1, 0.5, 2, 1.5}));
  {
    const WallGuard guard(g, dp);
    ParticleSet ps = moving({{1, 0.45}}, {{0.3, -1}});
    EXPECT_EQ(guard.apply(ps), 1u);
    EXPECT_NEAR(at(ps, Field::position, 0)[0], 1.0, 1e-12);
    EXPECT_NEAR(at(ps, Field::position, 0)[1], 0.5 - 0.25 * dp, 1e-12);
    // Behind the vertex both segments' normals point up: the velocity into the wall along the
    // mean normal (vertical) is removed.
    EXPECT_NEAR(at(ps, Field::velocity, 0)[1], 0.0, 1e-12);
    EXPECT_NEAR(at(ps, Field::velocity, 0)[0], 0.3, 1e-12);
  }
  // A circular bowl of 80 segments (radius 1, centre (1, 1.2)): random points behind it within
  // the band, deeper than dp/4, go to dp/4 behind the closest point over the whole line: the
  // guard's cells of candidate segments give the same point as the search over all segments.
  std::vector<double> arc;
  for (int k = 0; k <= 80; ++k) {
    const double a = pi + pi * k / 80;
    arc.push_back(1 + std::cos(a));
    arc.push_back(1.2 + std::sin(a));
  }
  g.wall_lines.assign(1, make_polyline(arc));
  const WallGuard guard(g, dp);
  std::mt19937 random(7);
  std::uniform_real_distribution<double> angle(pi + 0.05, 2 * pi - 0.05), depth(0.0126, 0.149);
  std::vector<Point2> x, v;
  for (int k = 0; k < 500; ++k) {
    const double a = angle(random), r = 1 + depth(random);
    x.push_back({1 + r * std::cos(a), 1.2 + r * std::sin(a)});
    v.push_back({0, -1});
  }
  ParticleSet ps = moving(x, v);
  EXPECT_EQ(guard.apply(ps), x.size());
  for (std::size_t i = 0; i < x.size(); ++i) {
    const ClosestPoint p = closest_point(g.wall_lines[0], x[i]);
    ASSERT_LT(p.signed_distance, -0.25 * dp);
    EXPECT_EQ(at(ps, Field::position, i)[0], p.p[0] - 0.25 * dp * p.normal[0]) << i;
    EXPECT_EQ(at(ps, Field::position, i)[1], p.p[1] - 0.25 * dp * p.normal[1]) << i;
    // Put back, the particle lies dp/4 behind the line (within rounding) and stays there.
    EXPECT_NEAR(closest_point(g.wall_lines[0], at(ps, Field::position, i)).signed_distance,
                -0.25 * dp, 1e-12);
  }
  EXPECT_EQ(guard.apply(ps), 0u);
}

TEST(WallGuard, WorksOnThe3DTankFaces) {
  // A 1 m cube walled on all faces but the top; dp = 0.1 m, so dp/4 = 0.025 m.
  const double dp = 0.1;
  TankGeometry g;
  g.dim = 3;
  g.tank.upper = {1, 1, 1};
  g.walled = {true, true, true, true, true, false};
  g.wall_layers = 3;
  const WallGuard guard(g, dp);
  ParticleSet ps(3);
  const double a[3] = {0.5, 0.5, -0.05}, b[3] = {1.04, 0.5, 0.5}, c[3] = {0.5, 0.5, 1.5};
  for (const double* x : {a, b, c}) ps.add(x, Kind::fluid, 0, 1.0, 1000.0);
  ps.set_n_active(3);
  double* v = ps.data(Field::velocity);
  for (int k = 0; k < 9; ++k) v[k] = -1;  // every particle moving towards -x, -y, -z
  v[3] = 1;                               // the second one towards the +x face it is behind
  EXPECT_EQ(guard.apply(ps), 2u);
  const double* x = ps.data(Field::position);
  EXPECT_EQ(x[2], -0.25 * dp);       // back from the bottom
  EXPECT_EQ(v[2], 0.0);              // its motion into the bottom removed
  EXPECT_EQ(v[0], -1.0);             // the rest kept
  EXPECT_EQ(x[3], 1.0 + 0.25 * dp);  // back from the +x face
  EXPECT_EQ(v[3], 0.0);
  EXPECT_EQ(x[8], 1.5);  // above the open top: not a wall
}
