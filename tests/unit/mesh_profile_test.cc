// Survey profiles (`geohazard mesh`): a profile CSV becomes a .geo with one physical surface per
// material and named boundary curves, meshed into quadrilaterals that tile the profile's
// polygon; every malformed CSV is rejected naming its line. Also the reference site geometries
// of meshes/sites/, against the dimensions of meshes/sites/README.md.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <random>
#include <sstream>

#include "meshes/gmsh_reader.h"
#include "meshes/profile.h"
#include "meshes/profile_mesh.h"
#include "test_support.h"

using geohazard::meshes::GmshMesh;
using geohazard::meshes::read_gmsh;
using geohazard::testing_support::input_error_message;
namespace fs = std::filesystem;
namespace meshes = geohazard::meshes;

namespace {

const std::string sites = std::string(GEOHAZARD_SOURCE_DIR) + "/meshes/sites";

/// The scratch folder of this run (the process id keeps concurrent runs apart); removed when
/// the test program ends.
const fs::path& scratch_root() {
  struct Root {
    fs::path path =
        fs::path(testing::TempDir()) / ("mesh_profile_test-" + std::to_string(getpid()));
    ~Root() {
      std::error_code ec;
      fs::remove_all(path, ec);
    }
  };
  static const Root root;
  return root.path;
}

fs::path scratch(const std::string& name) {
  const fs::path dir = scratch_root() / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::string write(const fs::path& path, const std::string& text) {
  std::ofstream(path) << text;
  return path.string();
}

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Shoelace area of a closed polygon [m^2], positive counter-clockwise.
double shoelace(const std::vector<std::array<double, 2>>& p) {
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const auto& u = p[i];
    const auto& v = p[(i + 1) % p.size()];
    a += 0.5 * (u[0] * v[1] - v[0] * u[1]);
  }
  return a;
}

double cell_area(const GmshMesh& m, std::size_t c) {
  std::vector<std::array<double, 2>> q;
  for (unsigned v : m.quads[c]) q.push_back(m.points[v]);
  return shoelace(q);
}

/// Area of each physical surface; fails the test on a cell that is not counter-clockwise.
std::map<std::string, double> material_areas(const GmshMesh& m) {
  std::map<std::string, double> out;
  for (std::size_t c = 0; c < m.quads.size(); ++c) {
    const double a = cell_area(m, c);
    EXPECT_GT(a, 0) << m.file << ": cell " << c << " has no positive area";
    for (const auto& [name, tag] : m.materials)
      if (tag == m.quad_material[c]) out[name] += a;
  }
  return out;
}

/// Length of the edges of a boundary group [m].
double boundary_length(const GmshMesh& m, const std::string& name) {
  double l = 0;
  for (const auto& e : m.boundary_edges)
    if (e[2] == m.boundaries.at(name))
      l += std::hypot(m.points[e[1]][0] - m.points[e[0]][0], m.points[e[1]][1] - m.points[e[0]][1]);
  return l;
}

std::vector<std::string> names(const std::map<std::string, unsigned>& groups) {
  std::vector<std::string> out;
  for (const auto& [n, t] : groups) out.push_back(n);
  return out;
}

// A slope of sand on clay with a water table that leaves the ground on the slope, so that a
// pond covers the toe (x > 22.5 m) and the right side lies wholly below the water.
const char* slope_csv = R"(# a test slope
# name = test_slope
# mesh_size = 2
# base = -10
# below.surface = sand
# below.clay_top = clay
polyline,x,z
surface,0,12
surface,10,12
surface,30,2
surface,50,2
water_table,0,8
water_table,50,3
clay_top,0,4
clay_top,50,-2
)";

}  // namespace

TEST(MeshProfile, ParserReadsHeaderPolylinesAndMaterials) {
  const auto dir = scratch("parser");
  const auto p = meshes::read_profile(write(dir / "slope.csv", slope_csv));
  EXPECT_EQ(p.name, "test_slope");
  EXPECT_EQ(p.mesh_size, 2.0);
  EXPECT_EQ(p.base, -10.0);
  EXPECT_EQ(p.left, 0.0);
  EXPECT_EQ(p.right, 50.0);
  ASSERT_EQ(p.surface.points.size(), 4u);
  EXPECT_EQ(p.surface.lines.front(), 8);
  EXPECT_EQ(p.surface.z(20), 7.0);
  ASSERT_EQ(p.interfaces.size(), 1u);
  EXPECT_EQ(p.interfaces[0].name, "clay_top");
  ASSERT_TRUE(p.water_table.has_value());
  EXPECT_EQ(p.water_table->points.size(), 2u);
  EXPECT_EQ(p.materials(), (std::vector<std::string>{"sand", "clay"}));
}

TEST(MeshProfile, MeshTilesTheProfilePolygonWithNamedGroups) {
  const auto dir = scratch("slope");
  const std::string csv = write(dir / "slope.csv", slope_csv);
  const auto s = meshes::mesh_profile(csv, {});
  EXPECT_EQ(s.geo, (dir / "slope.geo").string());
  EXPECT_EQ(s.msh, (dir / "slope.msh").string());
  const GmshMesh m = read_gmsh(s.msh, "");
  EXPECT_EQ(s.n_cells, m.quads.size());
  EXPECT_GT(m.quads.size(), 200u);

  EXPECT_EQ(names(m.materials), (std::vector<std::string>{"clay", "sand"}));
  EXPECT_EQ(
      names(m.boundaries),
      (std::vector<std::string>{"base", "left_above_water", "left_below_water", "right_below_water",
                                "surface_above_water", "surface_below_water"}));
  EXPECT_EQ(names(m.interfaces), (std::vector<std::string>{"water_table"}));

  // Areas from the profile's points by the shoelace formula.
  const double total = shoelace({{0, -10}, {50, -10}, {50, 2}, {30, 2}, {10, 12}, {0, 12}});
  const double clay = shoelace({{0, -10}, {50, -10}, {50, -2}, {0, 4}});
  const auto area = material_areas(m);
  EXPECT_NEAR(area.at("clay") + area.at("sand"), total, 1e-9 * total);
  EXPECT_NEAR(area.at("clay"), clay, 1e-9 * clay);
  EXPECT_NEAR(s.material_area.at("sand"), total - clay, 1e-9 * total);

  // The water table leaves the ground where 8 - x/10 = 12 - (x - 10)/2, at x = 22.5: the
  // pond covers the surface from there (slope and toe), the left side is split at z = 8.
  const double slope = std::hypot(20.0, 10.0);
  EXPECT_NEAR(boundary_length(m, "surface_below_water"), 20 + slope * 7.5 / 20, 1e-9);
  EXPECT_NEAR(boundary_length(m, "left_below_water"), 18, 1e-9);
  EXPECT_NEAR(boundary_length(m, "left_above_water"), 4, 1e-9);
  EXPECT_NEAR(boundary_length(m, "right_below_water"), 12, 1e-9);
  EXPECT_NEAR(boundary_length(m, "base"), 50, 1e-9);
}

TEST(MeshProfile, LayersThatPinchOutAndSizeOverride) {
  // Interfaces given bottom first; the upper one reaches the ground surface at x = 20 and
  // follows it to x = 30, so the top layer exists only on the left.
  const auto dir = scratch("pinch");
  const std::string csv = write(dir / "pinch.csv", R"(# base = 0
# below.surface = fill
# below.b = rock
# below.a = silt
polyline,x,z
b,0,2
b,40,2
surface,0,10
surface,20,6
surface,30,6
surface,40,8
a,0,5
a,20,6
a,30,6
a,40,4
)");
  meshes::ProfileMeshOptions options;
  options.mesh_size = 1;
  options.output = (dir / "out.geo").string();
  const auto s = meshes::mesh_profile(csv, options);
  EXPECT_EQ(s.mesh_size, 1.0);
  const GmshMesh m = read_gmsh(s.msh, "");
  const auto area = material_areas(m);
  const double total = shoelace({{0, 0}, {40, 0}, {40, 8}, {30, 6}, {20, 6}, {0, 10}});
  const double rock = 40 * 2;
  const double fill = shoelace({{0, 5}, {20, 6}, {0, 10}}) + shoelace({{30, 6}, {40, 4}, {40, 8}});
  EXPECT_NEAR(area.at("rock"), rock, 1e-9 * total);
  EXPECT_NEAR(area.at("fill"), fill, 1e-9 * total);
  EXPECT_NEAR(area.at("silt"), total - rock - fill, 1e-9 * total);
  EXPECT_EQ(names(m.boundaries), (std::vector<std::string>{"base", "left", "right", "surface"}));
  EXPECT_EQ(read_text(dir / "out.geo").find("lc = 1;") != std::string::npos, true);
}

TEST(MeshProfile, RandomProfilesTileTheirLayers) {
  // Random grounds with up to three interfaces on the ground's abscissae (which touch each
  // other and the ground where their depth fractions are equal or 1) and a water table on
  // abscissae of its own that crosses everything: every layer's meshed area must equal its
  // integral, exact by the trapezoid rule on the union of the abscissae.
  std::mt19937 rng(20261213);
  std::uniform_real_distribution<double> u(0, 1);
  const auto dir = scratch("random");
  for (int trial = 0; trial < 12; ++trial) {
    const double base = -5 - 10 * u(rng);
    const int n = 3 + static_cast<int>(6 * u(rng));
    std::vector<double> x{0};
    for (int i = 1; i < n; ++i) x.push_back(x.back() + 2 + 20 * u(rng));
    std::vector<double> ground;
    for (int i = 0; i < n; ++i) ground.push_back(5 + 15 * u(rng));
    const int n_if = static_cast<int>(4 * u(rng));
    const double levels[] = {1, 1, 0.8, 0.5, 0.5, 0.2, 0};
    std::vector<std::vector<double>> fraction(n_if, std::vector<double>(n));
    for (int i = 0; i < n; ++i) {
      std::vector<double> f;
      for (int j = 0; j < n_if; ++j) f.push_back(levels[static_cast<int>(7 * u(rng))]);
      std::sort(f.rbegin(), f.rend());
      for (int j = 0; j < n_if; ++j) fraction[j][i] = f[j];
    }
    std::ostringstream csv;
    csv << std::setprecision(17) << "# base = " << base << "\n# mesh_size = 3\n"
        << "# below.surface = top\n";
    for (int j = 0; j < n_if; ++j) csv << "# below.i" << j << " = m" << j << "\n";
    csv << "polyline,x,z\n";
    for (int i = 0; i < n; ++i) csv << "surface," << x[i] << "," << ground[i] << "\n";
    std::vector<std::vector<double>> layer(n_if, std::vector<double>(n));
    for (int j = 0; j < n_if; ++j)
      for (int i = 0; i < n; ++i) {
        layer[j][i] = base + fraction[j][i] * (ground[i] - base);
        csv << "i" << j << "," << x[i] << "," << layer[j][i] << "\n";
      }
    double wx = -5 * u(rng);
    while (wx < x.back() + 5) {
      csv << "water_table," << wx << "," << base - 2 + 24 * u(rng) << "\n";
      wx += 1 + 15 * u(rng);
    }
    const std::string file = write(dir / ("trial" + std::to_string(trial) + ".csv"), csv.str());
    SCOPED_TRACE(csv.str());
    const auto s = meshes::mesh_profile(file, {});
    const GmshMesh m = read_gmsh(s.msh, "");
    auto area = material_areas(m);
    auto integral = [&](const std::vector<double>& hi, const std::vector<double>& lo) {
      double a = 0;
      for (int i = 0; i + 1 < n; ++i)
        a += 0.5 * (x[i + 1] - x[i]) * (hi[i] - lo[i] + hi[i + 1] - lo[i + 1]);
      return a;
    };
    const std::vector<double> bottom(n, base);
    const double total = integral(ground, bottom);
    double meshed = 0;
    for (const auto& [name, a] : area) meshed += a;
    EXPECT_NEAR(meshed, total, 1e-9 * total);
    for (int j = 0; j <= n_if; ++j) {
      const auto& hi = j == 0 ? ground : layer[j - 1];
      const auto& lo = j == n_if ? bottom : layer[j];
      const std::string name = j == 0 ? "top" : "m" + std::to_string(j - 1);
      EXPECT_NEAR(area.count(name) ? area.at(name) : 0.0, integral(hi, lo), 1e-9 * total) << name;
    }
    EXPECT_NEAR(boundary_length(m, "base"), x.back(), 1e-9 * x.back());
    double left = 0;
    for (const char* b : {"left_below_water", "left_above_water"})
      if (m.boundaries.count(b)) left += boundary_length(m, b);
    EXPECT_NEAR(left, ground.front() - base, 1e-9 * total);
  }
}

TEST(MeshProfile, BadProfilesNameTheFileAndTheLine) {
  struct Case {
    std::string name, text;
    std::vector<std::string> expected;
  };
  const std::string head = "# base = -5\n# mesh_size = 1\n# below.surface = soil\n";
  const std::vector<Case> cases = {
      {"empty", "", {"line 1", "empty"}},
      {"blank_only", "\n\n  \n", {"line 1", "empty"}},
      {"x_not_increasing",
       head + "polyline,x,z\nsurface,0,1\nsurface,10,2\nsurface,5,1\n",
       {"line 7", "x = 5", "line 6", "increasing"}},
      {"interface_crosses_surface",
       head + "# below.clay = clay\npolyline,x,z\nsurface,0,2\nsurface,10,2\nclay,0,0\n"
              "clay,5,3\nclay,10,0\n",
       {"line 9", "'clay'", "crosses the ground surface", "x = 5"}},
      {"interfaces_cross",
       head + "# below.a = a\n# below.b = b\npolyline,x,z\nsurface,0,5\nsurface,10,5\na,0,1\n"
              "a,10,3\nb,0,2\nb,10,0\n",
       {"line 11", "'b' crosses interface 'a' (line 9)"}},
      {"interface_below_base",
       head + "# below.clay = clay\npolyline,x,z\nsurface,0,2\nsurface,10,2\nclay,0,0\n"
              "clay,10,-6\n",
       {"line 9", "below the base"}},
      {"missing_column",
       head + "polyline,x,z\nsurface,0,1\nsurface,10\n",
       {"line 6", "missing columns"}},
      {"extra_column", head + "polyline,x,z\nsurface,0,1,3\n", {"line 5", "expected 3"}},
      {"no_column_line", head + "surface,0,1\nsurface,10,1\n", {"line 4", "polyline,x,z"}},
      {"not_a_number",
       head + "polyline,x,z\nsurface,0,1\nsurface,ten,1\n",
       {"line 6", "'ten' is not a number", "column x"}},
      {"header_not_a_number", "# base = low\n", {"line 1", "'low'"}},
      {"unknown_key",
       "# base = 0\n# mesh_sise = 2\n",
       {"line 2", "unknown header key 'mesh_sise'"}},
      {"repeated_key", "# base = 0\n# base = 1\n", {"line 2", "twice", "line 1"}},
      {"one_point", head + "polyline,x,z\nsurface,0,1\n", {"line 5", "1 point", "at least 2"}},
      {"no_surface",
       "# base = 0\n# below.a = a\npolyline,x,z\na,0,1\na,1,1\n",
       {"line 5", "no 'surface' polyline"}},
      {"no_material",
       "# base = 0\npolyline,x,z\nsurface,0,1\nsurface,1,1\n",
       {"line 3", "names no material", "below.surface"}},
      {"material_of_unknown_polyline",
       head + "# below.sand = sand\npolyline,x,z\nsurface,0,1\n"
              "surface,1,1\n",
       {"line 4", "no polyline 'sand'"}},
      {"surface_below_base",
       head + "polyline,x,z\nsurface,0,1\nsurface,10,-5\n",
       {"line 6", "not above the base"}},
      {"no_base",
       "# below.surface = soil\npolyline,x,z\nsurface,0,1\nsurface,1,1\n",
       {"line 4", "base"}},
  };
  const auto dir = scratch("bad");
  for (const auto& c : cases) {
    const std::string file = write(dir / (c.name + ".csv"), c.text);
    const std::string msg = input_error_message([&] { meshes::read_profile(file); });
    EXPECT_NE(msg.find(c.name + ".csv: line"), std::string::npos) << c.name << ": " << msg;
    for (const auto& e : c.expected)
      EXPECT_NE(msg.find(e), std::string::npos) << c.name << ": '" << e << "' missing in: " << msg;
  }
}

TEST(MeshProfile, ExistingOutputIsKeptWithoutOverwrite) {
  const auto dir = scratch("existing");
  const std::string csv = write(dir / "slope.csv", slope_csv);
  write(dir / "slope.msh", "a previous mesh\n");
  const std::string msg = input_error_message([&] { meshes::mesh_profile(csv, {}); });
  EXPECT_NE(msg.find("slope.msh"), std::string::npos) << msg;
  EXPECT_NE(msg.find("--overwrite"), std::string::npos) << msg;
  EXPECT_EQ(read_text(dir / "slope.msh"), "a previous mesh\n");
  EXPECT_FALSE(fs::exists(dir / "slope.geo"));
  meshes::ProfileMeshOptions options;
  options.overwrite = true;
  meshes::mesh_profile(csv, options);
  EXPECT_NE(read_text(dir / "slope.msh"), "a previous mesh\n");
  // Nothing but the CSV, the .geo and the .msh: the temporary files are gone.
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file();
  EXPECT_EQ(n, 3u);
}

TEST(MeshProfile, AMeshSizeThatCannotFitIsRefusedBeforeGmshStarts) {
  // The dumpsite's 415 m x 65 m profile at 1 mm: about 2e10 cells, far past any memory.
  const auto dir = scratch("too-fine");
  fs::copy_file(sites + "/msw_dumpsite.csv", dir / "site.csv");
  meshes::ProfileMeshOptions options;
  options.mesh_size = 1e-3;
  const std::string msg =
      input_error_message([&] { meshes::mesh_profile((dir / "site.csv").string(), options); });
  for (const char* s : {"site.csv", "mesh_size", "e+10 cells", "GB of memory"})
    EXPECT_NE(msg.find(s), std::string::npos) << "missing '" << s << "' in: " << msg;
  std::size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file();
  EXPECT_EQ(n, 1u) << "something besides the CSV was written";
  // Its own size (2 m) is accepted by the estimate.
  EXPECT_NO_THROW(meshes::check_mesh_memory(meshes::read_profile((dir / "site.csv").string()), 2));
}

namespace {

struct CliRun {
  int status = -1;
  std::string err;
};

CliRun run_mesh(const fs::path& dir, const std::string& args) {
  const std::string cmd = "cd '" + dir.string() + "' && '" + GEOHAZARD_BINARY + "' mesh " + args +
                          " > stdout.txt 2> stderr.txt";
  const int status = std::system(cmd.c_str());
  CliRun r;
  r.err = read_text(dir / "stderr.txt");
  fs::remove(dir / "stdout.txt");
  fs::remove(dir / "stderr.txt");
  EXPECT_TRUE(WIFEXITED(status)) << cmd;
  r.status = WEXITSTATUS(status);
  return r;
}

}  // namespace

TEST(MeshProfileCli, BadProfileExitsWith2NamingTheLineAndWritesNothing) {
  const auto dir = scratch("cli_bad");
  write(dir / "bad.csv",
        "# base = 0\n# below.surface = soil\npolyline,x,z\nsurface,0,1\n"
        "surface,1,abc\n");
  const CliRun r = run_mesh(dir, "bad.csv");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("bad.csv: line 5"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(dir / "bad.geo"));
  EXPECT_FALSE(fs::exists(dir / "bad.msh"));
}

TEST(MeshProfileCli, ExistingOutputExitsWith2UnlessOverwrite) {
  const auto dir = scratch("cli_existing");
  write(dir / "slope.csv", slope_csv);
  write(dir / "mine.geo", "// keep me\n");
  CliRun r = run_mesh(dir, "slope.csv --output mine.geo");
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("mine.geo"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("--overwrite"), std::string::npos) << r.err;
  EXPECT_EQ(read_text(dir / "mine.geo"), "// keep me\n");
  EXPECT_FALSE(fs::exists(dir / "mine.msh"));

  r = run_mesh(dir, "slope.csv --output mine.geo --overwrite --size 4");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_NE(read_text(dir / "mine.geo").find("lc = 4;"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "mine.msh"));
  EXPECT_GT(read_gmsh((dir / "mine.msh").string(), "").quads.size(), 10u);
}

// The reference geometries, against the dimensions of meshes/sites/README.md.

TEST(SiteGeometries, MswDumpsiteMatchesItsDimensionsAndItsProfile) {
  const GmshMesh m = read_gmsh(sites + "/msw_dumpsite.geo", "");
  const auto area = material_areas(m);
  ASSERT_EQ(names(m.materials), (std::vector<std::string>{"foundation", "waste"}));
  // Foundation 415 m x 15 m; waste: west flank 50 m x 25 m / 2, bench 10 m x 25 m, upper
  // flank (25 + 50) / 2 x 50 m, crest 80 m x 50 m, east flank 125 m x 50 m / 2.
  EXPECT_NEAR(area.at("foundation"), 415.0 * 15, 1e-9 * 6225);
  EXPECT_NEAR(area.at("waste"), 625.0 + 250 + 1875 + 4000 + 3125, 1e-9 * 9875);
  for (const char* b : {"base", "left_below_water", "left_above_water", "right_below_water",
                        "right_above_water", "surface_above_water"})
    EXPECT_EQ(m.boundaries.count(b), 1u) << b;
  EXPECT_EQ(m.interfaces.count("water_table"), 1u);
  EXPECT_NEAR(boundary_length(m, "left_below_water"), 12, 1e-9);  // base -15 to leachate -3
  // The committed .geo is what the tool makes of the committed CSV.
  const auto p = meshes::read_profile(sites + "/msw_dumpsite.csv");
  EXPECT_EQ(meshes::profile_geo(p, p.mesh_size, "msw_dumpsite.csv"),
            read_text(sites + "/msw_dumpsite.geo"));
}

TEST(SiteGeometries, CoalAshPondMatchesItsDimensions) {
  const GmshMesh m = read_gmsh(sites + "/coal_ash_pond.geo", "");
  const auto area = material_areas(m);
  EXPECT_NEAR(area.at("foundation"), 200.0 * 10, 1e-9);
  EXPECT_NEAR(area.at("starter_dyke"), (45.0 + 5) / 2 * 10, 1e-9);
  EXPECT_NEAR(area.at("raise_dyke"), 2 * (24.0 + 4) / 2 * 5, 1e-9);
  // Ash: (135 + 155) / 2 x 10 + (136 + 146) / 2 x 5 + (126 + 132) / 2 x 3.
  EXPECT_NEAR(area.at("ash"), 1450.0 + 705 + 387, 1e-9);
  EXPECT_EQ(names(m.boundaries),
            (std::vector<std::string>{"base", "left_below_water", "right", "surface_above_water",
                                      "surface_below_water"}));
  // Pond bed 132 m at z = 18 and 1 m of the raise's face (1V:2H) below the level z = 19.
  EXPECT_NEAR(boundary_length(m, "surface_below_water"), 132 + std::hypot(2.0, 1.0), 1e-9);
}

TEST(SiteGeometries, EarthDamMatchesItsDimensions) {
  const GmshMesh m = read_gmsh(sites + "/earth_dam.geo", "");
  const auto area = material_areas(m);
  EXPECT_NEAR(area.at("foundation"), 320.0 * 12, 1e-9);
  EXPECT_NEAR(area.at("core"), (6.0 + 44) / 2 * 38, 1e-9);
  // Dam: base 2.5 x 43 + 6 + 2 x 43 = 199.5 m, crest 6 m, 43 m high; the core inside.
  // The shells, split at the dam axis x = 170.5 m: each side of the dam less its half core.
  EXPECT_NEAR(area.at("upstream_shell"), 107.5 * 43 / 2 + 3 * 43 - 475, 1e-9);
  EXPECT_NEAR(area.at("downstream_shell"), 86.0 * 43 / 2 + 3 * 43 - 475, 1e-9);
  EXPECT_NEAR(area.at("upstream_shell") + area.at("downstream_shell"), (199.5 + 6) / 2 * 43 - 950,
              1e-9);
  EXPECT_EQ(names(m.boundaries),
            (std::vector<std::string>{"base", "crest", "downstream", "downstream_ground",
                                      "left_below_water", "right", "upstream_above_water",
                                      "upstream_below_water"}));
  // Reservoir bed (60 m) and upstream face below the level z = 32 (2.5H:1V).
  EXPECT_NEAR(boundary_length(m, "upstream_below_water"), 60 + 32 * std::hypot(2.5, 1.0), 1e-9);
  EXPECT_NEAR(boundary_length(m, "crest"), 6, 1e-9);
}
