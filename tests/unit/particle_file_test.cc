// Particles from an HDF5 file (geometry.particle_file): a scene whose soil comes from a file of
// the very particles its block would make runs exactly as the block scene; the file's initial
// stress, velocity and material reach the particles; a broken file is an input error naming it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>

#include "core/hdf5_file.h"
#include "core/parameters.h"
#include "pipelines/scene.h"
#include "sph/geometry.h"
#include "sph/sph_stage.h"
#include "test_support.h"

using namespace geohazard;

namespace {
const std::string scene_file = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/k0-column.prm";

std::string fresh_dir(const std::string& name) {
  const std::string dir = testing::TempDir() + "/particle_file/" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// The fluid lattice points of the K0 column's block (0.2 m x 1 m, dp = 0.05 m) in fill order.
std::vector<double> column_positions() {
  std::vector<double> x;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 4; ++i) {
      x.push_back(0.0 + (i + 0.5) * 0.05);
      x.push_back(0.0 + (j + 0.5) * 0.05);
    }
  return x;
}

struct StageRun {
  std::vector<std::vector<double>> summary;
  sph::ParticleSet initial{2};
};

StageRun run(const std::vector<std::string>& overrides, const std::string& dir) {
  pipelines::Scene scene(scene_file, overrides);
  sph::SphStage& stage = *scene.sph_stage();
  stage.set_progress(false);
  StageRun out;
  stage.observe({0.0}, [&](double, const sph::ParticleSet& ps) { out.initial = ps; });
  stage.run(dir);
  out.summary = stage.summary().rows();
  return out;
}
}  // namespace

TEST(ParticleFile, TheSameParticlesFromAFileRunExactlyAsTheirBlock) {
  const std::string dir = fresh_dir("same");
  const std::string file = dir + "/column.h5";
  {
    core::Hdf5Writer w(file);
    w.write("position", column_positions());
    w.close();
  }
  const std::vector<std::string> common = {"sph.end_time=0.05", "sph.soil.initial_stress=zero"};
  auto with = [&](std::vector<std::string> extra) {
    extra.insert(extra.begin(), common.begin(), common.end());
    return extra;
  };
  const StageRun block = run(with({}), fresh_dir("block"));
  const StageRun from_file =
      run(with({"geometry.fluid=", "geometry.particle_file=" + file}), fresh_dir("file"));
  ASSERT_EQ(block.summary.size(), from_file.summary.size());
  ASSERT_GT(block.summary.size(), 3u);
  for (std::size_t r = 0; r < block.summary.size(); ++r)
    for (std::size_t c = 0; c < block.summary[r].size(); ++c)
      EXPECT_EQ(block.summary[r][c], from_file.summary[r][c]) << "row " << r << " column " << c;
}

TEST(ParticleFile, InitialStressVelocityAndMaterialComeWithTheParticles) {
  const std::string dir = fresh_dir("fields");
  const std::string file = dir + "/column.h5";
  const std::vector<double> x = column_positions();
  const std::size_t n = x.size() / 2;
  std::vector<double> stress(6 * n), velocity(2 * n);
  std::vector<std::int32_t> material(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double sv = -2000 * 9.81 * (1.0 - x[2 * i + 1]);
    const double s[6] = {0.5 * sv, sv, 0.4 * sv, 0.01 * sv, 0, 0};
    for (int c = 0; c < 6; ++c) stress[6 * i + c] = s[c];
    velocity[2 * i] = 0.001 * double(i);
    velocity[2 * i + 1] = -0.002;
    material[i] = 0;
  }
  {
    core::Hdf5Writer w(file);
    w.write("position", x);
    w.write("stress", stress);
    w.write("velocity", velocity);
    w.write("material", material);
    w.close();
  }
  const StageRun r = run({"sph.end_time=0.001", "geometry.fluid=", "geometry.particle_file=" + file,
                     "sph.soil.initial_stress=file"},
                    fresh_dir("fields-run"));
  const sph::ParticleSet& ps = r.initial;
  std::size_t checked = 0;
  for (std::size_t k = 0; k < ps.size(); ++k) {
    if (ps.kind()[k] != sph::Kind::fluid) continue;
    const std::size_t i = static_cast<std::size_t>(ps.id()[k]);  // the file index
    ASSERT_LT(i, n);
    for (int c = 0; c < 6; ++c) EXPECT_EQ(ps.data(sph::Field::stress)[6 * k + c], stress[6 * i + c]);
    for (int d = 0; d < 2; ++d) EXPECT_EQ(ps.data(sph::Field::position)[2 * k + d], x[2 * i + d]);
    for (int d = 0; d < 2; ++d) EXPECT_EQ(ps.data(sph::Field::velocity)[2 * k + d], velocity[2 * i + d]);
    EXPECT_EQ(ps.material()[k], material[i]);
    ++checked;
  }
  EXPECT_EQ(checked, n);
}

TEST(ParticleFile, BrokenFilesAreInputErrorsNamingTheFileAndTheDataset) {
  const std::string dir = fresh_dir("broken");
  const std::vector<double> x = column_positions();
  auto message = [&](const std::string& name, auto write) {
    const std::string file = dir + "/" + name + ".h5";
    {
      core::Hdf5Writer w(file);
      write(w);
      w.close();
    }
    return testing_support::input_error_message([&] {
      pipelines::Scene scene(scene_file, {"geometry.fluid=", "geometry.particle_file=" + file});
    });
  };
  auto has = [](const std::string& m, std::vector<std::string> parts) {
    for (const auto& p : parts)
      if (m.find(p) == std::string::npos) return false;
    return true;
  };
  std::string m = message("no_position", [&](core::Hdf5Writer& w) { w.write("velocity", x); });
  EXPECT_TRUE(has(m, {"no_position.h5", "position", "not found"})) << m;
  m = message("odd_size", [&](core::Hdf5Writer& w) { w.write("position", std::vector<double>{0.1, 0.2, 0.3}); });
  EXPECT_TRUE(has(m, {"odd_size.h5", "position", "multiple of the dimension 2"})) << m;
  m = message("nan", [&](core::Hdf5Writer& w) {
    auto y = x;
    y[7] = std::numeric_limits<double>::quiet_NaN();
    w.write("position", y);
  });
  EXPECT_TRUE(has(m, {"nan.h5", "position", "particle 3", "not finite"})) << m;
  m = message("outside", [&](core::Hdf5Writer& w) {
    auto y = x;
    y[0] = 5;
    w.write("position", y);
  });
  EXPECT_TRUE(has(m, {"outside.h5", "particle 0", "outside the tank"})) << m;
  m = message("short_material", [&](core::Hdf5Writer& w) {
    w.write("position", x);
    w.write("material", std::vector<std::int32_t>{0, 1});
  });
  EXPECT_TRUE(has(m, {"short_material.h5", "material", "2 values for 80 particles"})) << m;
  m = message("nan_velocity", [&](core::Hdf5Writer& w) {
    w.write("position", x);
    auto v = x;
    v[1] = std::numeric_limits<double>::infinity();
    w.write("velocity", v);
  });
  EXPECT_TRUE(has(m, {"nan_velocity.h5", "velocity", "particle 0", "not finite"})) << m;
  // A material index the module has no material for (the soil of this scene has one).
  m = message("unknown_material", [&](core::Hdf5Writer& w) {
    w.write("position", x);
    std::vector<std::int32_t> mat(x.size() / 2, 0);
    mat[5] = 2;
    w.write("material", mat);
  });
  EXPECT_TRUE(has(m, {"unknown_material.h5", "material", "particle 5", "2", "soil", "1 material"}))
      << m;
  // The file and the block both make the same particles: two sources overlap.
  const std::string file = dir + "/overlap.h5";
  {
    core::Hdf5Writer w(file);
    w.write("position", x);
    w.close();
  }
  m = testing_support::input_error_message(
      [&] { pipelines::Scene scene(scene_file, {"geometry.particle_file=" + file}); });
  EXPECT_TRUE(has(m, {"geometry.particle_file", "overlap", "closer than dp/2"})) << m;
}

TEST(Summary, ReportsTheDepositFrontBesideTheFurthestParticle) {
  // A body 10 columns wide and 5 particles thick at dp = 0.02 m, with a sheet one particle thick
  // running 6 columns ahead of it: the front is the sheet's tip, the deposit front (at least two
  // particles thick) the body's last column, and the sheet's mass lies beyond it.
  const double dp = 0.02;
  std::vector<double> x;
  for (int j = 0; j < 5; ++j)
    for (int i = 0; i < 10; ++i) x.insert(x.end(), {(i + 0.5) * dp, (j + 0.5) * dp});
  for (int i = 10; i < 16; ++i) x.insert(x.end(), {(i + 0.5) * dp, 0.5 * dp});
  const std::string dir = fresh_dir("deposit");
  const std::string file = dir + "/sheet.h5";
  {
    core::Hdf5Writer w(file);
    w.write("position", x);
    w.close();
  }
  const std::string dam_break = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/dam-break.prm";
  auto first_row = [&](const std::string& thickness) {
    pipelines::Scene scene(dam_break, {"sph.dp=0.02", "geometry.fluid=", "sph.max_steps=1",
                                       "geometry.particle_file=" + file,
                                       "output.deposit_thickness=" + thickness});
    sph::SphStage& stage = *scene.sph_stage();
    stage.set_progress(false);
    stage.run(fresh_dir("deposit-run-" + thickness));
    return stage.summary().rows().front();
  };
  const auto row = first_row("2");
  const double mass = 1000 * dp * dp;
  EXPECT_DOUBLE_EQ(row[4], 15.5 * dp);      // front position: the sheet's tip
  EXPECT_DOUBLE_EQ(row[7], 9.5 * dp);       // deposit front: the body's last column
  EXPECT_DOUBLE_EQ(row[8], 6 * mass);       // the sheet beyond it
  const auto thin = first_row("1");
  EXPECT_DOUBLE_EQ(thin[7], thin[4]);       // one particle thick: the deposit is the front
  EXPECT_DOUBLE_EQ(thin[8], 0.0);
  const auto thick = first_row("6");
  EXPECT_TRUE(std::isnan(thick[7]));        // nowhere six particles thick
  EXPECT_NEAR(thick[8], 56 * mass, 1e-12 * 56 * mass);  // so all the mass lies beyond
}

namespace {
const std::string transport_scene =
    std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/convection-onset.prm";

/// The convection box's lattice (1 m x 1 m, dp = 0.05 m) in fill order, and c = z with a
/// marker on particle 7.
void write_transport_file(const std::string& file, double marker) {
  std::vector<double> x, c;
  for (int j = 0; j < 20; ++j)
    for (int i = 0; i < 20; ++i) {
      x.insert(x.end(), {(i + 0.5) * 0.05, (j + 0.5) * 0.05});
      c.push_back((j + 0.5) * 0.05);
    }
  c[7] = marker;
  core::Hdf5Writer w(file);
  w.write("position", x);
  w.write("concentration", c);
  w.close();
}
}  // namespace

TEST(ParticleFile, TheTransportTakesItsInitialConcentrationFromTheFile) {
  const std::string dir = fresh_dir("concentration");
  const std::string file = dir + "/c.h5";
  write_transport_file(file, 0.3);
  pipelines::Scene scene(transport_scene, {"geometry.fluid=", "geometry.particle_file=" + file,
                                           "sph.end_time=1", "output.visual_interval=0"});
  sph::SphStage& stage = *scene.sph_stage();
  stage.set_progress(false);
  sph::ParticleSet initial(2);
  stage.observe({0.0}, [&](double, const sph::ParticleSet& ps) { initial = ps; });
  stage.run(dir + "/out");
  const double* x = initial.data(sph::Field::position);
  const double* c = initial.data(sph::Field::concentration);
  std::size_t seen = 0;
  for (std::size_t i = 0; i < initial.size(); ++i) {
    if (initial.kind()[i] != sph::Kind::fluid) continue;
    ++seen;
    const double expected = initial.id()[i] == 7 ? 0.3 : x[2 * i + 1];
    EXPECT_NEAR(c[i], expected, 1e-15) << "particle " << initial.id()[i];
  }
  EXPECT_EQ(seen, 400u);
}

TEST(ParticleFile, AConcentrationOutsideTheScenesRangeIsAnInputErrorNamingTheParticle) {
  const std::string dir = fresh_dir("concentration_range");
  auto message = [&](double marker, std::vector<std::string> extra) {
    const std::string file = dir + "/c.h5";
    write_transport_file(file, marker);
    extra.insert(extra.end(), {"geometry.fluid=", "geometry.particle_file=" + file});
    return testing_support::input_error_message(
        [&] { pipelines::Scene scene(transport_scene, extra); });
  };
  // The density follows c (rho_s = 1200 kg/m3): the laws hold over [0, 1].
  std::string m = message(1.2, {});
  EXPECT_NE(m.find("c.h5"), std::string::npos) << m;
  EXPECT_NE(m.find("concentration"), std::string::npos) << m;
  EXPECT_NE(m.find("particle 7"), std::string::npos) << m;
  EXPECT_NE(m.find("[0, 1]"), std::string::npos) << m;
  m = message(-0.01, {});
  EXPECT_NE(m.find("particle 7"), std::string::npos) << m;
  m = message(std::numeric_limits<double>::quiet_NaN(), {});
  EXPECT_NE(m.find("particle 7"), std::string::npos) << m;
  // Without a density or viscosity law c above c_0 is a concentration like any other.
  {
    const std::string file = dir + "/c.h5";
    write_transport_file(file, 1.2);
    EXPECT_NO_THROW(pipelines::Scene(
        transport_scene,
        {"geometry.fluid=", "geometry.particle_file=" + file, "sph.transport.solute_density=0"}));
  }
  // The constant initial value is held to the same range.
  m = testing_support::input_error_message([&] {
    pipelines::Scene scene(transport_scene, {"sph.transport.initial_concentration=1.5"});
  });
  EXPECT_NE(m.find("sph.transport.initial_concentration"), std::string::npos) << m;
}
