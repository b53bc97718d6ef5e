// The FEM stage under MPI: `mpirun -np 2 geohazard run` gives the same fields as one process,
// to the solver tolerance. The K0 column with a water table (refined twice, 160 cells) is split
// over the ranks by p4est; the integral measures of every field that run.json records must agree
// to 1e-8 relative (CG stops at 1e-12 of the residual; AMG differs between partitions).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <string>

#include "fem_init/fem_state.h"

namespace fs = std::filesystem;

namespace {

nlohmann::json run_with_ranks(int ranks, const fs::path& root, const std::string& scene,
                              const std::string& settings, const std::string& log_flag = "--quiet",
                              const std::string& name = "") {
  const fs::path out = root / (name.empty() ? "np" + std::to_string(ranks) : name);
  fs::remove_all(out);
  // CI runs as root; more ranks than cores need --oversubscribe.
  const std::string cmd =
      "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np " +
      std::to_string(ranks) + " '" + GEOHAZARD_BINARY + "' run '" + GEOHAZARD_SOURCE_DIR +
      "/pipelines/scenes/" + scene + "' " + log_flag + " --output '" + out.string() + "' " +
      settings + " > '" + (root / "log.txt").string() + "' 2>&1";
  const int status = std::system(cmd.c_str());
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
  std::ifstream in(out / "run.json");
  if (!in) return {};
  return nlohmann::json::parse(in)["stages"]["fem"];
}

}  // namespace

TEST(FemMpi, TwoRanksGiveTheFieldsOfOne) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "mpirun is not installed (Debian: openmpi-bin)";
  const fs::path root = fs::path(testing::TempDir()) / ("fem_mpi_test-" + std::to_string(getpid()));
  fs::create_directories(root);
  const std::string column = "fem-k0-column.prm";
  const std::string settings =
      "--set fem.refinements=2 --set fem.pore_pressure.model=hydrostatic --set "
      "fem.pore_pressure.water_table=6.3";
  const nlohmann::json one = run_with_ranks(1, root, column, settings);
  const nlohmann::json three = run_with_ranks(3, root, column, settings);
  const nlohmann::json two = run_with_ranks(2, root, column, settings);
  ASSERT_FALSE(one.is_null());
  ASSERT_FALSE(two.is_null());
  ASSERT_FALSE(three.is_null());
  EXPECT_EQ(three["mpi ranks"], 3);
  EXPECT_EQ(one["mpi ranks"], 1);
  EXPECT_EQ(two["mpi ranks"], 2);
  // Quiet, neither rank printed a log line.
  std::ifstream quiet_log(root / "log.txt");
  const std::string quiet((std::istreambuf_iterator<char>(quiet_log)),
                          std::istreambuf_iterator<char>());
  EXPECT_EQ(quiet.find("ParaView files"), std::string::npos) << quiet;
  EXPECT_EQ(one["cells"], two["cells"]);
  EXPECT_EQ(one["displacement dofs"], two["displacement dofs"]);
  const double scale_stress = std::abs(one["integral stress_eff_yy [Pa m^2]"].get<double>());
  for (const char* key : {"displacement L2 norm [m^2]", "max nodal displacement [m]",
                          "integral stress_eff_xx [Pa m^2]", "integral stress_eff_yy [Pa m^2]",
                          "integral stress_eff_zz [Pa m^2]", "integral stress_eff_xy [Pa m^2]",
                          "integral pore_pressure [Pa m^2]", "area [m^2]"}) {
    const double a = one[key].get<double>(), b = two[key].get<double>();
    const double c = three[key].get<double>();
    // Shear integrates to zero: compare it against the vertical stress scale.
    const double scale = std::string(key).find("xy") != std::string::npos
                             ? scale_stress
                             : std::max(std::abs(a), 1e-300);
    EXPECT_LE(std::abs(a - b), 1e-8 * scale) << key << ": " << a << " (1 rank) vs " << b;
    EXPECT_LE(std::abs(a - c), 1e-8 * scale) << key << ": " << a << " (1 rank) vs " << c << " (3)";
  }
  // Each rank wrote its own piece of the field output.
  EXPECT_TRUE(fs::exists(root / "np2" / "fem" / "fem_0000.0.vtu"));
  EXPECT_TRUE(fs::exists(root / "np2" / "fem" / "fem_0000.1.vtu"));
  EXPECT_TRUE(fs::exists(root / "np2" / "fem" / "fem.pvd"));
  // The hand-off file lists the cells in the same order whatever the partition, with the same
  // values to the solver tolerance.
  const auto s1 = geohazard::fem_init::read_fem_state((root / "np1" / "fem" / "fem_state.h5").string());
  for (const char* ranks : {"np2", "np3"}) {
    const auto s2 =
        geohazard::fem_init::read_fem_state((root / ranks / "fem" / "fem_state.h5").string());
    ASSERT_EQ(s1.n_cells, s2.n_cells) << ranks;
    EXPECT_EQ(s1.vertices, s2.vertices) << ranks;
    EXPECT_EQ(s1.xy, s2.xy) << ranks;
    ASSERT_EQ(s1.stress_eff.size(), s2.stress_eff.size()) << ranks;
    double worst = 0;
    for (std::size_t i = 0; i < s1.stress_eff.size(); ++i)
      worst = std::max(worst, std::abs(s1.stress_eff[i] - s2.stress_eff[i]));
    EXPECT_LE(worst, 1e-8 * scale_stress / one["area [m^2]"].get<double>()) << ranks;
  }
  // Not quiet, only rank 0 prints: each log line once.
  run_with_ranks(2, root, column, settings, "", "np2-log");
  std::ifstream log(root / "log.txt");
  const std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
  std::size_t lines = 0;
  for (auto at = text.find("ParaView files"); at != std::string::npos;
       at = text.find("ParaView files", at + 1))
    ++lines;
  EXPECT_EQ(lines, 1u) << text;
  std::error_code ec;
  fs::remove_all(root, ec);
}

// Elasto-plastic gravity loading of the Griffiths & Lane slope (2 m elements, a fifth of the
// points yield): Newton's iterations on two ranks follow the same path, so the fields agree to
// far below the Newton tolerance (1e-6 of the weight); 1e-7 relative is asserted.
TEST(FemMpi, TwoRanksGiveTheElastoPlasticFieldsOfOne) {
  if (std::system("command -v mpirun > /dev/null 2>&1") != 0)
    GTEST_SKIP() << "mpirun is not installed (Debian: openmpi-bin)";
  const fs::path root =
      fs::path(testing::TempDir()) / ("fem_mpi_plastic_test-" + std::to_string(getpid()));
  fs::create_directories(root);
  const std::string slope = "griffiths-lane-slope.prm";
  const std::string settings =
      "--set fem.refinements=0 --set fem.mesh_size_factor=2 --set "
      "fem.factor_of_safety.enabled=false";
  const nlohmann::json one = run_with_ranks(1, root, slope, settings);
  const nlohmann::json two = run_with_ranks(2, root, slope, settings);
  ASSERT_FALSE(one.is_null());
  ASSERT_FALSE(two.is_null());
  EXPECT_GT(one["elasto-plastic loading"]["yielding share of quadrature points"].get<double>(), 0.1);
  EXPECT_NEAR(one["elasto-plastic loading"]["yielding share of quadrature points"].get<double>(),
              two["elasto-plastic loading"]["yielding share of quadrature points"].get<double>(),
              1e-12);
  for (const char* key : {"displacement L2 norm [m^2]", "max nodal displacement [m]",
                          "integral stress_eff_xx [Pa m^2]", "integral stress_eff_yy [Pa m^2]",
                          "integral stress_eff_zz [Pa m^2]", "integral stress_eff_xy [Pa m^2]"}) {
    const double a = one[key].get<double>(), b = two[key].get<double>();
    EXPECT_LE(std::abs(a - b), 1e-7 * std::abs(a)) << key << ": " << a << " (1 rank) vs " << b;
  }
  std::error_code ec;
  fs::remove_all(root, ec);
}
