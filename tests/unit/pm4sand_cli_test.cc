// `geohazard element-test` with bad input: exit status 2, a message naming the option or
// parameter, and no output directory written.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

struct CliResult {
  int status;
  std::string err;
};

CliResult run_cli(const std::string& args, const fs::path& work) {
  const std::string err_file = (work / "stderr.txt").string();
  const std::string cmd = std::string(GEOHAZARD_BINARY) + " element-test " + args + " -o \"" +
                          (work / "out").string() + "\" --no-plots 2> \"" + err_file +
                          "\" > /dev/null";
  const int raw = std::system(cmd.c_str());
  std::ifstream f(err_file);
  std::stringstream s;
  s << f.rdbuf();
  return {WIFEXITED(raw) ? WEXITSTATUS(raw) : -1, s.str()};
}

fs::path fresh(const std::string& name) {
  const fs::path p = fs::path(testing::TempDir()) / ("pm4sand_cli_" + name);
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

}  // namespace

TEST(Pm4SandCli, UnknownParameterIsRejected) {
  const fs::path w = fresh("unknown");
  const CliResult r = run_cli("--param h0=0.5", w);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("'h0'"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("h_0"), std::string::npos) << r.err;  // the list of known names
  EXPECT_FALSE(fs::exists(w / "out"));
}

TEST(Pm4SandCli, NonNumericValueIsRejected) {
  const fs::path w = fresh("text");
  const CliResult r = run_cli("--param D_R=dense", w);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("D_R"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("dense"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(w / "out"));
}

TEST(Pm4SandCli, OutOfRangeValueIsRejected) {
  const fs::path w = fresh("range");
  const CliResult r = run_cli("--param nu=0.7", w);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("nu"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(w / "out"));
}

TEST(Pm4SandCli, CycleAndStrainLimitsOutOfRangeOrNanAreRejected) {
  for (const std::string option : {"--max-cycles -5", "--max-cycles nan", "--max-cycles 0",
                                   "--gamma-max -0.1", "--gamma-max nan", "--gamma-max 0"}) {
    const fs::path w = fresh("limits");
    const CliResult r = run_cli(option, w);
    EXPECT_EQ(r.status, 2) << option << ": " << r.err;
    const std::string name = option.substr(2, option.find(' ') - 2);
    EXPECT_NE(r.err.find(name), std::string::npos) << option << ": " << r.err;
    EXPECT_FALSE(fs::exists(w / "out")) << option;
  }
}

TEST(Pm4SandCli, UnknownProtocolIsRejected) {
  const fs::path w = fresh("protocol");
  const CliResult r = run_cli("--protocol triaxial", w);
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find("protocol"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(w / "out"));
}

TEST(Pm4SandCli, UndrainedCyclicWritesTablesAndResolvedParameters) {
  const fs::path w = fresh("ok");
  const CliResult r = run_cli(
      "--protocol undrained-cyclic --param D_R=0.35 --param G_0=476 --param h_po=0.53 "
      "--csr 0.15 --max-cycles 20",
      w);
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(fs::exists(w / "out" / "pm4sand_undrained_cyclic.csv"));
  std::ifstream f(w / "out" / "run.json");
  std::stringstream s;
  s << f.rdbuf();
  // the resolved secondary parameters are in run.json: h_0 = max(0.3, (0.25 + 0.35)/2) = 0.3
  EXPECT_NE(s.str().find("\"h_0\": 0.3"), std::string::npos) << s.str();
  EXPECT_NE(s.str().find("A_do_resolved"), std::string::npos);
}
