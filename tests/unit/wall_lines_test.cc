// Wall lines and fluid polygons in a scene (sph/geometry.h): the fill on the particle lattice
// leaves no fluid behind a line, puts the wall particles on the same lattice without gaps or
// doubles, fills polygons that share an edge without doubling a particle, and gives each wall
// particle its image and mirror in the line.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

#include "core/parameters.h"
#include "pipelines/scene.h"
#include "sph/geometry.h"
#include "sph/particles.h"

using namespace geohazard;
using namespace geohazard::sph;

namespace {
constexpr double pi = 3.14159265358979323846;

struct Filled {
  TankGeometry geometry;
  ParticleSet ps{2};
};

Filled fill(const std::vector<std::string>& overrides) {
  const core::Parameters prm = core::read_scene(
      pipelines::scene_schema(),
      std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/hydrostatic-incline.prm", overrides);
  const double dp = prm.real("sph.dp"), h = prm.real("sph.h_over_dp") * dp;
  Filled f;
  f.geometry = read_geometry(prm, 2, dp, 2 * h);
  f.ps.require(Field::pressure);
  f.ps.require(Field::wall_mirror);
  f.ps.require(Field::wall_image);
  fill_particles(f.geometry, dp, {1000}, 9.81, f.ps);
  fill_wall_fields(f.geometry, f.ps);
  return f;
}

std::pair<long, long> lattice_index(const double* x, double dp) {
  return {std::lround(x[0] / dp - 0.5), std::lround(x[1] / dp - 0.5)};
}
}  // namespace

TEST(WallLines, TheInclineSceneSharesOneLatticeBetweenWaterAndGround) {
  const double dp = 0.05;
  const Filled f = fill({});
  const Polyline& ground = f.geometry.wall_lines.at(0);
  const double* x = f.ps.data(Field::position);
  std::set<std::pair<long, long>> seen;
  std::size_t line_walls = 0;
  for (std::size_t i = 0; i < f.ps.size(); ++i) {
    const double* xi = x + 2 * i;
    // Every particle on the lattice x = (i + 1/2) dp, at most one per lattice point.
    EXPECT_NEAR(xi[0] / dp - 0.5, std::round(xi[0] / dp - 0.5), 1e-9);
    EXPECT_NEAR(xi[1] / dp - 0.5, std::round(xi[1] / dp - 0.5), 1e-9);
    EXPECT_TRUE(seen.insert(lattice_index(xi, dp)).second) << xi[0] << ", " << xi[1];
    const double s = closest_point(ground, {xi[0], xi[1]}).signed_distance;
    if (f.ps.kind()[i] == Kind::fluid) {
      EXPECT_GE(s, 0) << "fluid behind the ground at " << xi[0] << ", " << xi[1];
    } else if (xi[0] > 0 && xi[0] < 2 && xi[1] > 0) {
      // A wall particle of the ground: within the band of wall_layers spacings behind it.
      EXPECT_LT(s, 0);
      EXPECT_GE(s, -3 * dp);
      ++line_walls;
    }
  }
  // The band behind the ground holds every lattice point inside the tank whose distance behind
  // the line is below 3 dp: counted here independently of the generator.
  std::size_t expected = 0;
  for (long j = 0; j < 24; ++j)
    for (long i = 0; i < 40; ++i) {
      const Point2 p{(i + 0.5) * dp, (j + 0.5) * dp};
      const double s = closest_point(ground, p).signed_distance;
      expected += s < 0 && s >= -3 * dp;
    }
  EXPECT_EQ(line_walls, expected);
  // The fluid fills the rest of the 2 m x 1 m block (area 2 - 0.69 (1.2 / 2 + 0.8) = 1.03 m2).
  std::size_t n_fluid = 0;
  for (std::size_t i = 0; i < f.ps.size(); ++i) n_fluid += f.ps.kind()[i] == Kind::fluid;
  const double area = 2.0 - 1.2 * std::tan(pi / 6) * (0.6 + 0.8);
  EXPECT_NEAR(n_fluid * dp * dp, area, 0.02 * area);
}

TEST(WallLines, WallParticlesOfTheInclineMirrorInIt) {
  const Filled f = fill({});
  const double* x = f.ps.data(Field::position);
  const double* image = f.ps.data(Field::wall_image);
  const double* M = f.ps.data(Field::wall_mirror);
  const Point2 n{-std::sin(pi / 6), std::cos(pi / 6)};
  int checked = 0;
  for (std::size_t i = 0; i < f.ps.size(); ++i) {
    if (f.ps.kind()[i] != Kind::wall) continue;
    const double* xi = x + 2 * i;
    // Behind the middle of the slope (away from its two corners).
    if (!(xi[0] > 0.3 && xi[0] < 0.9 && xi[1] > 0 && xi[1] < 0.6)) continue;
    const double depth = -(xi[0] * n[0] + xi[1] * n[1]);  // distance behind the slope line
    if (depth < 0 || depth > 0.15) continue;
    // The image lies as far in front of the slope as the particle lies behind it.
    EXPECT_NEAR(image[2 * i] - xi[0], 2 * depth * n[0], 1e-12);
    EXPECT_NEAR(image[2 * i + 1] - xi[1], 2 * depth * n[1], 1e-12);
    // The mirror is I - 2 n n^T: xx, yy, (zz = 1), xy.
    EXPECT_NEAR(M[6 * i + 0], 1 - 2 * n[0] * n[0], 1e-12);
    EXPECT_NEAR(M[6 * i + 1], 1 - 2 * n[1] * n[1], 1e-12);
    EXPECT_NEAR(M[6 * i + 2], 1, 0);
    EXPECT_NEAR(M[6 * i + 3], -2 * n[0] * n[1], 1e-12);
    ++checked;
  }
  EXPECT_GT(checked, 20);
}

TEST(WallLines, TwoPolygonsSharingASlantedEdgeFillEveryLatticePointOnce) {
  // The fluid block of the scene split into two polygons along a slanted line (and a third that
  // repeats a block): each lattice point of the block is filled exactly once.
  const std::string polygons = "0,0.7, 0.9,0.7, 1.3,1, 0,1, 0,0.7; 0.9,0.7, 2,0.7, 2,1, 1.3,1, 0.9,0.7";
  const Filled whole = fill({"geometry.wall_lines=", "geometry.walls=left,right,bottom",
                             "geometry.fluid=0,0.7,2,1"});
  const Filled split = fill({"geometry.wall_lines=", "geometry.walls=left,right,bottom",
                             "geometry.fluid=", "geometry.fluid_polygons=" + polygons});
  auto fluid_points = [](const Filled& f) {
    std::multiset<std::pair<long, long>> pts;
    const double* x = f.ps.data(Field::position);
    for (std::size_t i = 0; i < f.ps.size(); ++i)
      if (f.ps.kind()[i] == Kind::fluid) pts.insert(lattice_index(x + 2 * i, 0.05));
    return pts;
  };
  EXPECT_EQ(fluid_points(split), fluid_points(whole));
  EXPECT_EQ(fluid_points(whole).size(), 40u * 6u);
  // Hydrostatic pressure below the polygons' highest vertex (z = 1).
  const double* x = split.ps.data(Field::position);
  const double* p = split.ps.data(Field::pressure);
  for (std::size_t i = 0; i < split.ps.size(); ++i)
    if (split.ps.kind()[i] == Kind::fluid) {
      EXPECT_NEAR(p[i], 1000 * 9.81 * (1 - x[2 * i + 1]), 1e-9);
    }
}

TEST(WallLines, LayeredWallsKeepTheFluidHalfASpacingClear) {
  const double dp = 0.05;
  const Filled f = fill({"geometry.wall_line_particles=layers"});
  const Polyline& ground = f.geometry.wall_lines.at(0);
  const double* x = f.ps.data(Field::position);
  std::size_t crest = 0;
  for (std::size_t i = 0; i < f.ps.size(); ++i) {
    const double s = closest_point(ground, {x[2 * i], x[2 * i + 1]}).signed_distance;
    if (f.ps.kind()[i] == Kind::fluid) {
      EXPECT_GE(s, 0.5 * dp * (1 - 1e-9));
    } else if (x[2 * i] > 0 && x[2 * i] < 2 && x[2 * i + 1] > 0) {
      // Behind the line, in one of the layers at (k + 1/2) dp.
      const double k = -s / dp - 0.5;
      EXPECT_NEAR(k, std::round(k), 1e-9);
      EXPECT_GE(std::round(k), 0);
      EXPECT_LE(std::round(k), 2);
      crest += x[2 * i] > 1.3 && x[2 * i] < 1.9;
    }
  }
  // Behind 0.6 m of the horizontal crest: three layers of 0.6 / dp = 12 particles.
  EXPECT_EQ(crest, 36u);
}

TEST(WallLines, WallParticlesPastAnOpenFaceMirrorInTheirLine) {
  // The bowl has no tank walls: its rim's wall particles reach past the open faces x = 0 and
  // x = 2, and still take their image in the circle, not in the tank face.
  const core::Parameters prm = core::read_scene(
      pipelines::scene_schema(),
      std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/hydrostatic-bowl.prm", {});
  const double dp = prm.real("sph.dp"), h = prm.real("sph.h_over_dp") * dp;
  TankGeometry g = read_geometry(prm, 2, dp, 2 * h);
  ParticleSet ps(2);
  ps.require(Field::pressure);
  ps.require(Field::wall_mirror);
  ps.require(Field::wall_image);
  fill_particles(g, dp, {1000}, 9.81, ps);
  fill_wall_fields(g, ps);
  const double* x = ps.data(Field::position);
  const double* image = ps.data(Field::wall_image);
  int outside = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    // Below the rim (z < 1); above it the closest point is the line's open end, and the image
    // its point reflection there.
    if (ps.kind()[i] != Kind::wall || x[2 * i + 1] >= 1) continue;
    // Image and particle lie on one radius of the circle (centre (1, 1), radius 1), at the
    // same distance from it on either side.
    const double r = std::hypot(x[2 * i] - 1, x[2 * i + 1] - 1);
    const double ri = std::hypot(image[2 * i] - 1, image[2 * i + 1] - 1);
    EXPECT_NEAR(r - 1, 1 - ri, 2e-3) << x[2 * i] << ", " << x[2 * i + 1];
    outside += x[2 * i] < 0 || x[2 * i] > 2;
  }
  EXPECT_GT(outside, 0);
}
