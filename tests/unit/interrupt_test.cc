// An interrupted run (SIGTERM, as from a job scheduler, or Ctrl-C) writes a checkpoint, leaves
// every file complete under its final name, exits with 128 + signal, and can be continued.
#include <gtest/gtest.h>
#include <signal.h>
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

extern char** environ;
namespace fs = std::filesystem;

namespace {
/// Runs args; with signal_after_ms > 0 sends SIGTERM that long after the run has written its
/// first visual file (so the signal handlers are installed and the time loop has begun, however
/// loaded the machine), or after 120 s at the latest.
int spawn_and_wait(const std::vector<std::string>& args, int signal_after_ms,
                   const std::string& started_marker = "") {
  std::vector<char*> argv;
  for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
  argv.push_back(nullptr);
  pid_t pid = 0;
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, 2, "/dev/null", O_WRONLY, 0);
  EXPECT_EQ(posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ), 0);
  posix_spawn_file_actions_destroy(&actions);
  if (signal_after_ms > 0) {
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (!started_marker.empty() && !fs::exists(started_marker) &&
           std::chrono::steady_clock::now() < give_up)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    std::this_thread::sleep_for(std::chrono::milliseconds(signal_after_ms));
    kill(pid, SIGTERM);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}
}  // namespace

TEST(Interrupt, SigtermWritesCheckpointAndValidFilesThenRestartFinishes) {
  const std::string dir = testing::TempDir() + "/interrupt-run-" + std::to_string(getpid());
  fs::remove_all(dir);
  const std::string scene = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/dam-break.prm";
  // About 15 s of work at dp = 0.02 m: the signal arrives well inside the time loop.
  const int status = spawn_and_wait({GEOHAZARD_BINARY, "run", scene, "--output", dir, "--quiet",
                                     "--threads", "1", "--set", "sph.end_time=2"},
                                    1500, dir + "/sph/sph.pvd");
  EXPECT_EQ(status, 128 + SIGTERM);
  std::vector<fs::path> checkpoints;
  for (const auto& e : fs::directory_iterator(dir + "/state")) checkpoints.push_back(e.path());
  ASSERT_EQ(checkpoints.size(), 1u);
  // No temporary file is left anywhere, and the collection and manifest are complete.
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
  std::ifstream pvd(dir + "/sph/sph.pvd");
  const std::string text((std::istreambuf_iterator<char>(pvd)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("</VTKFile>"), std::string::npos);
  std::ifstream manifest(dir + "/run.json");
  const std::string json((std::istreambuf_iterator<char>(manifest)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"interrupted\""), std::string::npos);

  // The interrupted run continues from its checkpoint to the end time.
  const int resumed = spawn_and_wait({GEOHAZARD_BINARY, "run", scene, "--output", dir, "--quiet",
                                      "--threads", "2", "--set", "sph.end_time=0.4", "--restart",
                                      checkpoints.front().string()},
                                     0);
  EXPECT_EQ(resumed, 0);
}

TEST(Interrupt, SigtermStopsTheFemStrengthReductionWithItsStatusAndAManifest) {
  // The FEM stage writes no checkpoint: a signal in its Newton iterations ends the run at the
  // next iteration with 128 + signal and a run.json that says so (the factor of safety of this
  // slope takes minutes, so the signal lands inside it).
  const std::string dir = testing::TempDir() + "/interrupt-fem-" + std::to_string(getpid());
  fs::remove_all(dir);
  const std::string scene =
      std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/griffiths-lane-slope.prm";
  const int status = spawn_and_wait({GEOHAZARD_BINARY, "run", scene, "--output", dir, "--quiet",
                                     "--threads", "1"},
                                    1500, dir);
  EXPECT_EQ(status, 128 + SIGTERM);
  std::ifstream manifest(dir + "/run.json");
  const std::string json((std::istreambuf_iterator<char>(manifest)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"interrupted\""), std::string::npos);
  for (const auto& e : fs::recursive_directory_iterator(dir))
    EXPECT_NE(e.path().extension(), ".tmp") << e.path();
}
