// Seeding and mapping of the coupling stage (coupling/seeding.h) on a small FEM state built by
// hand: three quadrilaterals (two moving materials and a rigid one, one cell skewed), quadrature
// points of a 2 x 2 Gauss rule and a linear stress field.
#include "coupling/seeding.h"
#include "pipelines/scene.h"
#include "tests/unit/test_support.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <set>

using namespace geohazard;

namespace {
/// The linear field every quadrature point carries: sigma_c = a_c + b_c x + c_c y [Pa].
double field(int c, double x, double y) { return -1000.0 * (c + 1) + 37.0 * x * (c - 1.5) - 19620.0 * (2.0 - y); }

/// Cells: [0,1]x[0,1] material 1 (moving), [1,2]x[0,1] material 2 (moving), a skewed cell above
/// the first two with corners (0,1), (2,1), (2,1.6), (0,2) of material 3 (rigid).
fem_init::FemState make_state() {
  fem_init::FemState s;
  s.n_cells = 3;
  s.points_per_cell = 4;
  s.material_names = {{1, "waste"}, {2, "cover"}, {3, "base"}};
  s.material_id = {1, 2, 3};
  s.vertices = {0, 0, 1, 0, 1, 1, 0, 1,  1, 0, 2, 0, 2, 1, 1, 1,  0, 1, 2, 1, 2, 1.6, 0, 2};
  const double g = 1 / std::sqrt(3.0);
  for (std::size_t c = 0; c < s.n_cells; ++c) {
    const double* v = s.vertices.data() + 8 * c;
    for (double eta : {-g, g})
      for (double xi : {-g, g}) {
        // Bilinear map of the reference square, and its Jacobian determinant times the weight 1.
        const double N[4] = {(1 - xi) * (1 - eta) / 4, (1 + xi) * (1 - eta) / 4,
                             (1 + xi) * (1 + eta) / 4, (1 - xi) * (1 + eta) / 4};
        double x = 0, y = 0;
        for (int k = 0; k < 4; ++k) x += N[k] * v[2 * k], y += N[k] * v[2 * k + 1];
        const double dx_dxi = ((v[2] - v[0]) * (1 - eta) + (v[4] - v[6]) * (1 + eta)) / 4;
        const double dy_dxi = ((v[3] - v[1]) * (1 - eta) + (v[5] - v[7]) * (1 + eta)) / 4;
        const double dx_deta = ((v[6] - v[0]) * (1 - xi) + (v[4] - v[2]) * (1 + xi)) / 4;
        const double dy_deta = ((v[7] - v[1]) * (1 - xi) + (v[5] - v[3]) * (1 + xi)) / 4;
        s.xy.insert(s.xy.end(), {x, y});
        s.weight.push_back(dx_dxi * dy_deta - dx_deta * dy_dxi);
        for (int comp = 0; comp < 4; ++comp) s.stress_eff.push_back(field(comp, x, y));
        s.pore_pressure.push_back(9810.0 * (1.5 - y));
      }
  }
  return s;
}
}  // namespace

TEST(CellLocator, FindsTheCellOfEveryPointAsABruteForceSearchDoes) {
  const fem_init::FemState s = make_state();
  const coupling::CellLocator locator(s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> ux(-0.2, 2.2), uy(-0.2, 2.2);
  for (int k = 0; k < 2000; ++k) {
    const double x = ux(rng), y = uy(rng);
    // Brute force: inside the first cell, by the sign of the cross product with every edge.
    long expected = -1;
    for (std::size_t c = 0; c < s.n_cells && expected < 0; ++c) {
      bool in = true;
      for (int e = 0; e < 4; ++e) {
        const double* a = s.vertices.data() + 8 * c + 2 * e;
        const double* b = s.vertices.data() + 8 * c + 2 * ((e + 1) % 4);
        in = in && (b[0] - a[0]) * (y - a[1]) - (b[1] - a[1]) * (x - a[0]) >= 0;
      }
      if (in) expected = static_cast<long>(c);
    }
    EXPECT_EQ(locator.find(x, y), expected) << x << ", " << y;
  }
  // On the edge x = 1 shared by cells 0 and 1: the first.
  EXPECT_EQ(locator.find(1.0, 0.5), 0);
  EXPECT_EQ(locator.find(2.0, 1.6), 2);  // a corner of the domain
}

TEST(Seeding, FillsTheMovingCellsOnceEachAndCarriesTheirMassAndLinearStress) {
  const fem_init::FemState s = make_state();
  coupling::SeedOptions o;
  o.dp = 0.125;
  o.origin = {0, 0};
  o.moving = {{1, 0}, {2, 1}};
  o.density = {{1, 1200}, {2, 1800}};
  const coupling::SeededParticles p = coupling::seed_particles(s, o);
  // The lattice (i + 1/2) dp fills each unit square with 8 x 8 points, none from the rigid cell.
  ASSERT_EQ(p.size(), 128u);
  std::set<std::pair<long, long>> seen;
  std::size_t n[2] = {0, 0};
  double mass[2] = {0, 0};
  for (std::size_t k = 0; k < p.size(); ++k) {
    const double x = p.position[2 * k], y = p.position[2 * k + 1];
    EXPECT_TRUE(seen.insert({std::lround(x / o.dp - 0.5), std::lround(y / o.dp - 0.5)}).second);
    const int m = p.material[k];
    EXPECT_EQ(m, x < 1 ? 0 : 1);
    EXPECT_EQ(p.fem_material[k], x < 1 ? 1 : 2);
    ++n[m];
    mass[m] += p.mass[k];
    // The least-squares fit of a linear field through the quadrature points is the field.
    const double expected[4] = {field(0, x, y), field(1, x, y), field(2, x, y), field(3, x, y)};
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(p.stress[6 * k + c], expected[c], 1e-9 * 4e4) << "component " << c;
    EXPECT_EQ(p.stress[6 * k + 4], 0.0);
    EXPECT_NEAR(p.pore_pressure[k], 9810.0 * (1.5 - y), 1e-9 * 1e4);
  }
  EXPECT_EQ(n[0], 64u);
  EXPECT_EQ(n[1], 64u);
  // The particles carry the FEM mass of their material: density times cell area (1 m2 each).
  EXPECT_NEAR(mass[0], 1200.0, 1e-9);
  EXPECT_NEAR(mass[1], 1800.0, 1e-9);
  EXPECT_NEAR(p.fem_mass.at(1), 1200.0, 1e-9);
  // A lattice point on the shared edge belongs to one cell: shift the lattice onto x = 1.
  o.origin = {-0.0625, 0};
  const coupling::SeededParticles q = coupling::seed_particles(s, o);
  std::set<std::pair<long, long>> seen_q;
  for (std::size_t k = 0; k < q.size(); ++k)
    EXPECT_TRUE(seen_q.insert({std::lround((q.position[2 * k] - o.origin[0]) / o.dp - 0.5),
                               std::lround(q.position[2 * k + 1] / o.dp - 0.5)}).second);
  EXPECT_EQ(q.size(), 17u * 8u);  // columns x = 0, 0.125, ..., 2 on the edges included
}

TEST(CouplingScene, BadStagesAndKeysNameTheKey) {
  using geohazard::testing_support::input_error_message;
  const std::string scene = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/coupled-k0-column.prm";
  auto message = [&](std::vector<std::string> overrides) {
    return input_error_message([&] { pipelines::Scene s(scene, overrides); });
  };
  EXPECT_NE(message({"scene.stages=fem,sph"}).find("coupling stage between them"), std::string::npos);
  EXPECT_NE(message({"scene.stages=coupling,sph"}).find("list fem before it"), std::string::npos);
  EXPECT_NE(message({"scene.stages=sph,fem"}).find("in the order fem, coupling, sph"), std::string::npos);
  EXPECT_NE(message({"coupling.moving="}).find("coupling.moving"), std::string::npos);
  const std::string unknown = message({"coupling.moving=waste"});
  EXPECT_NE(unknown.find("'waste' is not a material of fem.materials"), std::string::npos) << unknown;
  EXPECT_NE(message({"sph.soil.initial_stress=k0"}).find("sph.soil.initial_stress"), std::string::npos);
  EXPECT_NE(message({"geometry.particle_file=x.h5"}).find("geometry.particle_file"), std::string::npos);
  EXPECT_NE(message({"scene.stages=fem,coupling", "coupling.at_rest_time=1"}).find("coupling.at_rest_time"),
            std::string::npos);
  // A scene of fem and coupling alone maps the state without an SPH stage.
  pipelines::Scene mapped(scene, {"scene.stages=fem,coupling"});
  EXPECT_EQ(mapped.sph_stage(), nullptr);
  EXPECT_NE(mapped.coupling_stage(), nullptr);
}

TEST(CouplingScene, AConsolidatingRunoutTakesTheHydraulicsOfTheFemSeepage) {
  // The ash pond's FEM stage solves a steady seepage with each material's k_h, k_v and
  // retention law: a consolidating runout carries them to its SPH materials (the ash's k_h =
  // 1e-6 and k_v = 5e-7 m/s; an isotropic dyke's k_v stays unset), an undrained one does not,
  // and a conflicting key names itself.
  const std::string scene = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/ash-pond.prm";
  pipelines::Scene flowing(scene, {"sph.soil.pore_pressure=consolidating"});
  const auto& prm = flowing.parameters();
  EXPECT_EQ(prm.real("sph.soil.ash.hydraulic_conductivity"), 1e-6);
  EXPECT_EQ(prm.real("sph.soil.ash.vertical_hydraulic_conductivity"), 5e-7);
  EXPECT_EQ(prm.real("sph.soil.raise_dyke.vertical_hydraulic_conductivity"), 0.0);
  EXPECT_EQ(prm.text("sph.soil.ash.retention"), "van_genuchten");
  EXPECT_EQ(prm.real("sph.soil.ash.g_a"), 2.0);
  EXPECT_EQ(prm.real("sph.soil.starter_dyke.g_n"), 2.5);
  EXPECT_EQ(prm.real("sph.soil.raise_dyke.hydraulic_conductivity"), 1e-5);
  pipelines::Scene trapped(scene, {});
  EXPECT_EQ(trapped.parameters().text("sph.soil.ash.retention"), "none");
  const std::string m = geohazard::testing_support::input_error_message([&] {
    pipelines::Scene s(scene, {"sph.soil.pore_pressure=consolidating",
                               "sph.soil.ash.hydraulic_conductivity=1e-3"});
  });
  EXPECT_NE(m.find("sph.soil.ash.hydraulic_conductivity"), std::string::npos) << m;
}

namespace {
/// Unit squares [x, x+1] x [y, y+1] of the given materials, corners counter-clockwise.
fem_init::FemState squares(const std::vector<std::array<int, 3>>& cells) {
  fem_init::FemState s;
  s.n_cells = cells.size();
  s.points_per_cell = 1;
  for (const auto& [x, y, material] : cells) {
    s.material_id.push_back(material);
    s.vertices.insert(s.vertices.end(), {double(x), double(y), x + 1.0, double(y), x + 1.0,
                                         y + 1.0, double(x), y + 1.0});
    s.xy.insert(s.xy.end(), {x + 0.5, y + 0.5});
    s.weight.push_back(1);
  }
  return s;
}
}  // namespace

TEST(GroundLines, FollowTheRigidMaterialUnderAndBesideTheMovingOne) {
  // Rigid (3) under a moving cell (1) and beyond its toe: the interface, then the rigid ground's
  // upward face, as one line run left to right (the rigid material on its right).
  const auto flat = coupling::ground_lines(squares({{0, 0, 3}, {1, 0, 3}, {0, 1, 1}}), {3});
  ASSERT_EQ(flat.size(), 1u);
  EXPECT_EQ(flat[0], (std::vector<double>{0, 1, 1, 1, 2, 1}));
  // A rigid step beside the moving cell: up its face (rigid on the right) and over its top; the
  // rigid cells' shared edge, the base and the sides are not ground.
  const auto step = coupling::ground_lines(squares({{0, 0, 3}, {1, 0, 3}, {0, 1, 1}, {1, 1, 3}}), {3});
  ASSERT_EQ(step.size(), 1u);
  EXPECT_EQ(step[0], (std::vector<double>{0, 1, 1, 1, 1, 2, 2, 2}));
  // No rigid material: no ground.
  EXPECT_TRUE(coupling::ground_lines(squares({{0, 0, 1}}), {3}).empty());
}
