// The binary as a user meets it outside the source tree: an unknown command named, the
// processor check of the build, and `cmake --install` to a prefix from which the binary runs the
// example scenes by name from any folder.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "core/cpu_check.h"
#include "core/error.h"

namespace fs = std::filesystem;

namespace {

struct Result {
  int status;
  std::string out, err;
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs cmd in work with stdout and stderr captured.
Result shell(const std::string& cmd, const fs::path& work) {
  const std::string full = "cd \"" + work.string() + "\" && " + cmd + " > \"" +
                           (work / "stdout.txt").string() + "\" 2> \"" +
                           (work / "stderr.txt").string() + "\"";
  const int raw = std::system(full.c_str());
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, read_text(work / "stdout.txt"),
          read_text(work / "stderr.txt")};
}

class Folder : public testing::Test {
 protected:
  void SetUp() override {
    const auto* info = testing::UnitTest::GetInstance()->current_test_info();
    work_ = fs::temp_directory_path() / ("geohazard-install-" + std::string(info->name()));
    fs::remove_all(work_);
    fs::create_directories(work_);
  }
  void TearDown() override { fs::remove_all(work_); }
  fs::path work_;
};

using CommandLine = Folder;
using Install = Folder;

}  // namespace

TEST_F(CommandLine, AnUnknownCommandIsNamedWithTheCommandsThereAre) {
  const Result r = shell(std::string(GEOHAZARD_BINARY) + " frobnicate scene.prm", work_);
  EXPECT_EQ(r.status, 2) << r.err;
  for (const char* s : {"error: unknown command 'frobnicate'", "run", "verify", "mesh"})
    EXPECT_NE(r.err.find(s), std::string::npos) << "missing '" << s << "' in: " << r.err;
}

TEST(ProcessorCheck, NamesEveryMissingExtensionAndNothingElse) {
  using namespace geohazard::core;
  char names[256];
  EXPECT_EQ(missing_cpu_features(cpu_avx2 | cpu_fma | cpu_bmi2, cpu_fma, names, sizeof names), 2);
  EXPECT_STREQ(names, "avx2, bmi2");
  EXPECT_EQ(missing_cpu_features(cpu_avx2, cpu_avx2 | cpu_avx512f, names, sizeof names), 0);
  EXPECT_STREQ(names, "");
  // A short buffer still counts every missing extension and stays terminated.
  char small[6];
  EXPECT_EQ(missing_cpu_features(cpu_avx2 | cpu_avx512bw, 0u, small, sizeof small), 2);
  EXPECT_LT(std::strlen(small), sizeof small);
}

TEST(ProcessorCheck, TheBuildRunsHereAndTheDefaultArchitectureIsPortable) {
  using namespace geohazard::core;
  // This binary started, so its processor has what the build uses.
  EXPECT_EQ(build_cpu_features & ~host_cpu_features(), 0u);
  if (std::string(GEOHAZARD_BUILD_ARCH) != "x86-64-v3") GTEST_SKIP() << GEOHAZARD_BUILD_ARCH;
  // The default: AVX2, FMA and BMI2, and no AVX-512, whatever the build machine has.
  for (unsigned f : {cpu_avx2, cpu_fma, cpu_bmi2}) EXPECT_TRUE(build_cpu_features & f) << f;
  for (unsigned f : {cpu_avx512f, cpu_avx512bw, cpu_avx512vl})
    EXPECT_FALSE(build_cpu_features & f) << f;
}

TEST_F(Install, APrefixRunsTheExampleScenesByNameFromAnyFolder) {
  const fs::path prefix = work_ / "prefix";
  const Result install = shell("cmake --install \"" + std::string(GEOHAZARD_BUILD_DIR) +
                                   "\" --prefix \"" + prefix.string() + "\"",
                               work_);
  ASSERT_EQ(install.status, 0) << install.out << install.err;
  const fs::path share = prefix / "share" / "geohazard";
  for (const fs::path& p : {prefix / "bin" / "geohazard", share / "pipelines/scenes/dumpsite.prm",
                            share / "meshes/sites/msw_dumpsite.geo", share / "scripts/plot_run.py",
                            share / "docs/design.md", share / "README.md"})
    EXPECT_TRUE(fs::exists(p)) << p;

  const fs::path elsewhere = work_ / "elsewhere";
  fs::create_directories(elsewhere);
  const std::string bin = "\"" + (prefix / "bin" / "geohazard").string() + "\"";
  // A site scene by name: its mesh is found relative to the installed scene.
  const Result check = shell(bin + " check dumpsite", elsewhere);
  EXPECT_EQ(check.status, 0) << check.out << check.err;
  EXPECT_NE(check.out.find("scene is valid"), std::string::npos) << check.out;
  EXPECT_NE((check.out + check.err).find((share / "pipelines/scenes/dumpsite.prm").string()),
            std::string::npos)
      << "the log does not say which example scene was taken:\n"
      << check.out << check.err;
  // A short run of an example scene, written where the user is, into a folder named after it;
  // run again by its bare name, that folder does not hide the example scene.
  const Result run = shell(
      bin + " run hydrostatic.prm -o hydrostatic --no-plots --set sph.end_time=0.002", elsewhere);
  EXPECT_EQ(run.status, 0) << run.out << run.err;
  EXPECT_TRUE(fs::exists(elsewhere / "hydrostatic" / "run.json"));
  const Result rerun = shell(bin + " check hydrostatic", elsewhere);
  EXPECT_EQ(rerun.status, 0) << rerun.out << rerun.err;
  // A name that is neither a file nor an example is still reported as the missing file.
  const Result missing = shell(bin + " check no-such-scene", elsewhere);
  EXPECT_EQ(missing.status, 2);
  EXPECT_NE(missing.err.find("no-such-scene"), std::string::npos) << missing.err;
}

TEST(LibraryErrors, ADealIIExceptionBecomesOneLineWithItsInformation) {
  using geohazard::core::one_line_message;
  // The layout of deal.II 9.4's ExceptionBase::what() (base/exceptions.cc), with a stack trace.
  const std::string rule = "--------------------------------------------------------\n";
  const std::string head = "\n" + rule +
                           "An error occurred in line <1045> of file </build/deal.ii/source/"
                           "lac/sparse_direct.cc> in function\n    void dealii::Solve()\n";
  const std::string with_info = head +
                                "The violated condition was: \n    status == UMFPACK_OK\n"
                                "Additional information: \n    UMFPACK routine umfpack_dl_numeric "
                                "returned error status 1.\n\n    The matrix is singular.\n\n"
                                "Stacktrace:\n-----------\n#0  /usr/lib/libdeal.ii.so: f()\n" +
                                rule;
  EXPECT_EQ(one_line_message(with_info),
            "deal.II: UMFPACK routine umfpack_dl_numeric returned error status 1. The matrix is "
            "singular.");
  const std::string condition_only = head + "The violated condition was: \n    n > 0\n" + rule;
  EXPECT_EQ(one_line_message(condition_only), "deal.II: n > 0");
  // Other text keeps its words, on one line.
  EXPECT_EQ(one_line_message("  HDF5 could not\n  open 'a.h5'\n"), "HDF5 could not open 'a.h5'");
}
