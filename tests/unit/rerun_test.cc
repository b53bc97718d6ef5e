// The hand-off between the stages of a run: `geohazard run SCENE --from coupling|sph` reruns the
// later stages from the saved state of the earlier one, refuses a scene whose earlier keys
// changed, and never touches the earlier stage's files; run.json names each stage's input and
// output files with their SHA-256; fem.mesh may be a survey profile CSV, meshed under fem/.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "core/hash.h"
#include "core/hdf5_file.h"
#include "pipelines/scene.h"
#include "tests/unit/test_support.h"

namespace fs = std::filesystem;
using namespace geohazard;

namespace {

const std::string column_scene =
    std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/coupled-k0-column.prm";

/// Runs scene with overrides into dir (from: the stage to rerun from, empty for all); returns
/// the exit status.
int run(const std::string& scene, const std::string& dir, std::vector<std::string> overrides,
        const std::string& from = "", bool plots = false) {
  pipelines::Scene s(scene, overrides);
  pipelines::RunOptions options;
  options.output_dir = dir;
  options.from = from;
  options.progress = false;
  options.plots = plots;
  options.threads = 1;
  return s.run(options);
}

nlohmann::json manifest(const std::string& dir) {
  std::ifstream in(dir + "/run.json");
  return nlohmann::json::parse(in);
}

long long modified_ns(const std::string& path) {
  struct stat st {};
  if (stat(path.c_str(), &st) != 0) return -1;
  return static_cast<long long>(st.st_mtim.tv_sec) * 1000000000LL + st.st_mtim.tv_nsec;
}

std::size_t particles_in(const std::string& h5) {
  return core::Hdf5Reader(h5).read_real("mass").size();
}

/// A fresh folder under the test's temporary directory.
std::string fresh(const std::string& name) {
  const std::string dir = testing::TempDir() + "/rerun-" + name;
  fs::remove_all(dir);
  return dir;
}

}  // namespace

TEST(Sha256, MatchesTheStandardsTestVectorsForTextAndFiles) {
  // FIPS 180-2, appendix B.1, and the empty message.
  EXPECT_EQ(core::sha256_text("abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(core::sha256_text(""),
            "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  // FIPS 180-2, appendix B.2 (448 bits over two blocks), through a file.
  const std::string dir = fresh("hash");
  fs::create_directories(dir);
  std::ofstream(dir + "/b2.txt") << "abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq";
  EXPECT_EQ(core::sha256_file(dir + "/b2.txt"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_NE(testing_support::input_error_message([&] { core::sha256_file(dir + "/none"); })
                .find(dir + "/none"),
            std::string::npos);
}

TEST(Rerun, FromCouplingKeepsTheFemStateAndMapsItAgainAtANewSpacing) {
  const std::string dir = fresh("coupling");
  ASSERT_EQ(run(column_scene, dir, {"sph.end_time=0.01"}), 0);
  const std::string state = dir + "/fem/fem_state.h5";
  const std::string particles = dir + "/coupling/particles_t0.h5";
  const std::string hash = core::sha256_file(state);
  const long long written = modified_ns(state);
  // The 1 m x 10 m column on the lattice of dp: (1 / dp) (10 / dp) particles.
  EXPECT_EQ(particles_in(particles), 4u * 40u);
  const nlohmann::json first = manifest(dir);
  // run.json names the files each stage read and wrote with their content hash, and the
  // coupling read the state the fem stage wrote.
  EXPECT_EQ(first["stages"]["fem"]["inputs"][0]["sha256"],
            core::sha256_file(std::string(GEOHAZARD_SOURCE_DIR) +
                              "/meshes/verification/k0_column.geo"));
  EXPECT_EQ(first["stages"]["fem"]["outputs"][0]["file"], "fem/fem_state.h5");
  EXPECT_EQ(first["stages"]["fem"]["outputs"][0]["sha256"], hash);
  EXPECT_EQ(first["stages"]["coupling"]["inputs"][0]["sha256"], hash);
  EXPECT_EQ(first["stages"]["sph"]["inputs"][0]["file"], "coupling/particles_t0.h5");
  EXPECT_EQ(first["stages"]["sph"]["inputs"][0]["sha256"], core::sha256_file(particles));
  EXPECT_EQ(first["scene_file sha256"], core::sha256_file(column_scene));
  for (const char* stage : {"fem", "coupling", "sph"})
    EXPECT_GT(first["stages"][stage]["wall time [s]"].get<double>(), 0) << stage;

  // Half the spacing, from the coupling: four times the particles, the fem state untouched.
  ASSERT_EQ(run(column_scene, dir, {"sph.end_time=0.01", "sph.dp=0.125"}, "coupling"), 0);
  EXPECT_EQ(core::sha256_file(state), hash);
  EXPECT_EQ(modified_ns(state), written);
  EXPECT_EQ(particles_in(particles), 8u * 80u);
  const nlohmann::json again = manifest(dir);
  EXPECT_EQ(again["rerun from"], "coupling");
  EXPECT_EQ(again["stages"]["fem"]["status"], "reused");
  EXPECT_EQ(again["stages"]["fem"]["state"]["sha256"], hash);
  // The reused stage keeps the record of the run that computed it.
  EXPECT_EQ(again["stages"]["fem"]["record of the run that wrote it"]["cells"],
            first["stages"]["fem"]["cells"]);
  EXPECT_EQ(again["stages"]["coupling"]["particles"], 640);
}

TEST(Rerun, FromSphKeepsTheMappedParticlesAndRunsTheRunoutAgain) {
  const std::string dir = fresh("sph");
  ASSERT_EQ(run(column_scene, dir, {"sph.end_time=0.01"}), 0);
  const std::string particles = dir + "/coupling/particles_t0.h5";
  const std::string hash = core::sha256_file(particles);
  const long long written = modified_ns(particles);
  // A later section may change: a longer runout from the same particles.
  ASSERT_EQ(run(column_scene, dir, {"sph.end_time=0.03"}, "sph"), 0);
  EXPECT_EQ(core::sha256_file(particles), hash);
  EXPECT_EQ(modified_ns(particles), written);
  const nlohmann::json m = manifest(dir);
  EXPECT_EQ(m["stages"]["coupling"]["status"], "reused");
  EXPECT_EQ(m["stages"]["sph"]["inputs"][0]["sha256"], hash);
  EXPECT_NEAR(m["stages"]["sph"]["time [s]"].get<double>(), 0.03, 1e-9);
  EXPECT_EQ(m["stages"]["sph"]["fluid particles"], 160);
}

TEST(Rerun, AChangedEarlierKeyOrAMissingStateIsAnInputErrorThatLosesNothing) {
  const std::string dir = fresh("refused");
  // No saved state yet: the message names the state file and the option.
  const std::string missing = testing_support::input_error_message(
      [&] { run(column_scene, dir, {}, "coupling"); });
  EXPECT_NE(missing.find(dir + "/fem/fem_state.h5"), std::string::npos) << missing;
  EXPECT_NE(missing.find("--from coupling"), std::string::npos) << missing;
  EXPECT_FALSE(fs::exists(dir)) << "a refused rerun creates nothing";

  ASSERT_EQ(run(column_scene, dir, {"sph.end_time=0.01"}), 0);
  const std::string state = dir + "/fem/fem_state.h5";
  const std::string particles = dir + "/coupling/particles_t0.h5";
  const std::string state_hash = core::sha256_file(state), particles_hash = core::sha256_file(particles);
  const long long summary_written = modified_ns(dir + "/sph/summary.csv");
  const auto refused = [&](std::vector<std::string> overrides, const std::string& from) {
    return testing_support::input_error_message([&] { run(column_scene, dir, overrides, from); });
  };
  // A FEM key differs from the one the state was made with: named, with both values.
  const std::string fem = refused({"fem.degree=1"}, "coupling");
  EXPECT_NE(fem.find("fem.degree"), std::string::npos) << fem;
  EXPECT_NE(fem.find("is '1' in the scene, but the state was made with '2'"), std::string::npos)
      << fem;
  // The same number written another way is the same setting.
  EXPECT_EQ(run(column_scene, dir, {"sph.end_time=1e-2", "fem.gravity=9.810"}, "sph"), 0);
  // The particles were seeded at another spacing than the scene's now.
  const std::string dp = refused({"sph.dp=0.125"}, "sph");
  EXPECT_NE(dp.find("sph.dp"), std::string::npos) << dp;
  EXPECT_NE(dp.find(particles), std::string::npos) << dp;
  const std::string trigger = refused({"coupling.at_rest_time=1"}, "sph");
  EXPECT_NE(trigger.find("coupling.at_rest_time"), std::string::npos) << trigger;
  // A scene without the coupling stage has nothing to rerun from.
  const std::string stages = refused({"scene.stages=fem"}, "coupling");
  EXPECT_NE(stages.find("scene.stages"), std::string::npos) << stages;
  // Nothing the refused reruns found was touched.
  EXPECT_EQ(core::sha256_file(state), state_hash);
  EXPECT_EQ(core::sha256_file(particles), particles_hash);
  EXPECT_GT(modified_ns(dir + "/sph/summary.csv"), summary_written)
      << "the accepted rerun from sph wrote a new summary";
}

TEST(Rerun, TheCommandLineEndsARefusedRerunWithStatusTwo) {
  const std::string dir = fresh("cli");
  const std::string cmd = std::string("'") + GEOHAZARD_BINARY + "' run '" + column_scene +
                          "' --quiet --output '" + dir + "' --from sph 2> '" + dir + ".err'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(dir + ".err");
  const std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(err.find("coupling/particles_t0.h5"), std::string::npos) << err;
}

TEST(SurveyProfileMesh, AProfileCsvAsTheFemMeshIsMeshedUnderFemWithTheProfilesArea) {
  // Two layers under a ground that falls from 12 m to 4 m: the areas follow from the polylines.
  const std::string dir = fresh("survey");
  fs::create_directories(dir);
  std::ofstream(dir + "/bank.csv") << R"(# name = bank
# mesh_size = 2
# base = -6
# below.surface = fill
# below.rock_top = rock
polyline,x,z
surface,0,12
surface,10,12
surface,26,4
surface,40,4
rock_top,0,0
rock_top,40,0
)";
  std::ofstream(dir + "/bank.prm") << R"(subsection scene
  set stages = fem
end
subsection fem
  set mesh             = bank.csv
  set mesh_size_factor = 1.5
  set materials        = fill: rho = 1800, E = 2e7, nu = 0.3; rock: rho = 2400, E = 1e9, nu = 0.25
  set boundaries       = base: fixed; left: roller_x; right: roller_x
end
)";
  ASSERT_EQ(run(dir + "/bank.prm", dir + "/out", {}), 0);
  EXPECT_TRUE(fs::is_regular_file(dir + "/out/fem/bank.geo"));
  EXPECT_TRUE(fs::is_regular_file(dir + "/out/fem/bank.msh"));
  const nlohmann::json m = manifest(dir + "/out");
  const auto& fem = m["stages"]["fem"];
  // fill: 10 x 12 + (12 + 4) / 2 x 16 + 14 x 4 = 304 m^2; rock: 40 x 6 = 240 m^2.
  EXPECT_NEAR(fem["area [m^2]"].get<double>(), 544.0, 1e-9 * 544.0);
  EXPECT_NEAR(fem["mesh from the survey profile"]["mesh size [m]"].get<double>(), 3.0, 1e-12);
  EXPECT_EQ(fem["mesh from the survey profile"]["geo"], "fem/bank.geo");
  EXPECT_EQ(fem["inputs"][0]["file"], fs::path(dir + "/bank.csv").lexically_normal().string());
  // Nothing is left in the system's temporary directory once the scene is gone.
  for (const auto& e : fs::directory_iterator(fs::temp_directory_path()))
    EXPECT_NE(e.path().filename().string().rfind(
                  "geohazard-mesh-" + std::to_string(getpid()) + "-", 0),
              0u)
        << e.path();
}

TEST(RunReport, AColumnAtRestHasNoRunoutAndTheRunWritesItsProfileAndPlots) {
  // The mapped K0 column between its walls stays where it is: the runout measures of
  // summary.csv are zero to the settling of a fraction of a spacing, the deposit profile is
  // the column's, and the plots are written (python3-matplotlib is one of the packages).
  const std::string dir = fresh("report");
  ASSERT_EQ(run(column_scene, dir, {"sph.end_time=0.05"}, "", true), 0);
  std::ifstream in(dir + "/sph/summary.csv");
  std::string header, row, last;
  std::getline(in, header);
  while (std::getline(in, row)) last = row;
  EXPECT_NE(header.find("runout +x from the toe [m]"), std::string::npos) << header;
  EXPECT_NE(header.find("mass outside the initial body [kg/m]"), std::string::npos) << header;
  std::vector<double> v;
  std::stringstream fields(last);
  for (std::string f; std::getline(fields, f, ',');) v.push_back(std::stod(f));
  ASSERT_EQ(v.size(), 15u);
  EXPECT_LT(std::abs(v[10]), 1e-3);  // runout +x [m], dp = 0.25 m
  EXPECT_LT(std::abs(v[11]), 1e-3);  // runout -x [m]
  EXPECT_DOUBLE_EQ(v[12], 0);        // moved volume
  EXPECT_DOUBLE_EQ(v[13], 0);        // mass outside
  EXPECT_DOUBLE_EQ(v[14], v[3]);     // one body: the runout's kinetic energy is all of it
  // The profile: four columns of 0.25 m, each 10 m of soil on the floor at y = 0.
  std::ifstream profile(dir + "/sph/deposit_profile.csv");
  std::getline(profile, header);
  int columns = 0;
  while (std::getline(profile, row)) {
    ++columns;
    std::vector<double> p;
    std::stringstream cells(row);
    for (std::string f; std::getline(cells, f, ',');) p.push_back(std::stod(f));
    ASSERT_EQ(p.size(), 6u) << row;
    EXPECT_NEAR(p[1], 0.0, 1e-12) << row;   // ground: the top wall layer + dp / 2
    EXPECT_NEAR(p[2], 10.0, 1e-12) << row;  // surface before
    EXPECT_NEAR(p[3], 10.0, 1e-3) << row;   // surface after
    EXPECT_NEAR(p[4], 10.0, 0.01) << row;   // thickness: sum of m / rho over the width
  }
  EXPECT_EQ(columns, 4);
  EXPECT_GT(fs::file_size(dir + "/sph/runout.png"), 1000u);
  EXPECT_GT(fs::file_size(dir + "/sph/deposit.png"), 1000u);
  const nlohmann::json m = manifest(dir);
  EXPECT_EQ(m["stages"]["sph"]["outputs"][1]["file"], "sph/deposit_profile.csv");
  // The ParaView state opens the files of every stage, and each file it names is there.
  EXPECT_EQ(m["paraview state"], "paraview_state.py");
  std::ifstream state(dir + "/paraview_state.py");
  std::vector<std::string> named;
  const std::string marker = "os.path.join(run_dir, '";
  while (std::getline(state, row))
    if (const auto at = row.find(marker); at != std::string::npos) {
      const auto start = at + marker.size();
      named.push_back(row.substr(start, row.find('\'', start) - start));
    }
  EXPECT_EQ(named, (std::vector<std::string>{"fem/fem.pvd", "coupling/particles_t0.vtp",
                                             "sph/sph.pvd"}));
  for (const auto& f : named) EXPECT_TRUE(fs::is_regular_file(dir + "/" + f)) << f;
}
