// An interrupted run (SIGTERM, as from a job scheduler, or Ctrl-C) writes a checkpoint, leaves
// every file complete under its final name, exits with 128 + signal, and can be continued.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>
#include <vector>

#include "core/hdf5_file.h"

extern char** environ;
namespace fs = std::filesystem;

namespace {
/// Runs args; with signal_after_ms > 0 sends signal (SIGTERM) that long after the run has written
/// its first visual file (so the signal handlers are installed and the time loop has begun, however
/// loaded the machine), or after 120 s at the latest. Returns the exit status, or 128 + the
/// signal that killed the process.
int spawn_and_wait(const std::vector<std::string>& args, int signal_after_ms,
                   const std::string& started_marker = "", int signal = SIGTERM) {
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
    kill(pid, signal);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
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

namespace {
std::string read_file(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}
}  // namespace

// A crash can leave the newest checkpoint cut short (or a disk can corrupt it): a restart from
// it continues from the checkpoint before it, says so naming both, and ends as the
// uninterrupted run did, bit for bit.
TEST(Checkpoint, ADamagedNewestCheckpointGivesWayToTheOneBeforeItAndTheRunEndsTheSame) {
  const std::string dir = testing::TempDir() + "/checkpoint-fallback-" + std::to_string(getpid());
  fs::remove_all(dir);
  const std::string scene = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/dam-break.prm";
  const std::string settings =
      " --quiet --threads 1 --no-plots --set sph.end_time=0.3 --set output.checkpoint_steps=150 "
      "--set output.checkpoints_kept=3";
  const std::string run = std::string("'") + GEOHAZARD_BINARY + "' run '" + scene + "' --output '" +
                          dir + "'" + settings;
  ASSERT_EQ(std::system((run + " 2> /dev/null").c_str()), 0);
  const std::string reference = read_file(dir + "/sph/summary.csv");
  std::vector<std::string> checkpoints;
  for (const auto& e : fs::directory_iterator(dir + "/state")) checkpoints.push_back(e.path());
  std::sort(checkpoints.begin(), checkpoints.end());
  ASSERT_GE(checkpoints.size(), 2u);
  const std::string newest = checkpoints.back(), before = checkpoints[checkpoints.size() - 2];
  // Cut the newest to half its size, as a crash in its write would have left it.
  fs::resize_file(newest, fs::file_size(newest) / 2);

  const std::string err = dir + ".err";
  const int status = std::system((run + " --restart '" + newest + "' 2> '" + err + "'").c_str());
  const std::string message = read_file(err);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << message;
  EXPECT_NE(message.find("warning: checkpoint " + newest + " cannot be used"), std::string::npos)
      << message;
  EXPECT_NE(message.find("continues from the one before it, " + before), std::string::npos)
      << message;
  EXPECT_NE(read_file(dir + "/run.json").find("\"restart_from\": \"" + before + "\""),
            std::string::npos);
  EXPECT_EQ(read_file(dir + "/sph/summary.csv"), reference);
  fs::remove_all(dir);
  fs::remove(err);
}

namespace {
/// The particle fields of a checkpoint that decide the rest of a run.
std::vector<std::vector<double>> particle_state(const std::string& checkpoint) {
  const geohazard::core::Hdf5Reader in(checkpoint);
  return {in.read_real("position"), in.read_real("velocity"), in.read_real("density")};
}

std::string newest_checkpoint(const std::string& dir) {
  std::vector<std::string> found;
  for (const auto& e : fs::directory_iterator(dir + "/state"))
    if (e.path().extension() == ".h5") found.push_back(e.path());
  std::sort(found.begin(), found.end());
  return found.empty() ? "" : found.back();
}
}  // namespace

// SIGKILL gives a run no chance to write anything: killed at three points of its time loop, each
// run restarts from the newest checkpoint on disk (one of them on two threads instead of one)
// and ends with the uninterrupted run's particles, bit for bit.
TEST(Checkpoint, ARunKilledAtAnyStepRestartsAndEndsBitwiseAsTheUninterruptedOne) {
  const std::string root = testing::TempDir() + "/sigkill-" + std::to_string(getpid());
  fs::remove_all(root);
  const std::string scene = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/dam-break.prm";
  auto args = [&](const std::string& dir) {
    return std::vector<std::string>{GEOHAZARD_BINARY,
                                    "run",
                                    scene,
                                    "--output",
                                    dir,
                                    "--quiet",
                                    "--threads",
                                    "1",
                                    "--no-plots",
                                    "--set",
                                    "sph.end_time=0.2",
                                    "--set",
                                    "output.checkpoint_steps=300"};
  };
  const std::string reference = root + "/reference";
  ASSERT_EQ(spawn_and_wait(args(reference), 0), 0);
  const std::string final_checkpoint = newest_checkpoint(reference);
  const auto expected = particle_state(final_checkpoint);

  int kills = 0;
  for (int delay_ms : {600, 1300, 2000}) {
    const std::string dir = root + "/killed-" + std::to_string(delay_ms);
    const int status = spawn_and_wait(args(dir), delay_ms, dir + "/sph/sph.pvd", SIGKILL);
    if (status == 0) continue;  // a fast machine ended the run before the kill
    ASSERT_EQ(status, 128 + SIGKILL);
    ++kills;
    const std::string from = newest_checkpoint(dir);
    ASSERT_FALSE(from.empty()) << "no checkpoint before the kill at " << delay_ms << " ms";
    ASSERT_LT(from, dir + "/state/" + fs::path(final_checkpoint).filename().string());
    std::vector<std::string> resumed = args(dir);
    resumed.insert(resumed.end(), {"--restart", from});
    // One restart takes another thread count: the results do not depend on it.
    if (delay_ms == 1300) resumed[7] = "2";
    ASSERT_EQ(spawn_and_wait(resumed, 0), 0) << "restart from " << from;
    const std::string last = newest_checkpoint(dir);
    EXPECT_EQ(fs::path(last).filename(), fs::path(final_checkpoint).filename());
    EXPECT_TRUE(particle_state(last) == expected) << "killed at " << delay_ms << " ms, restarted "
                                                  << "from " << from;
  }
  EXPECT_GE(kills, 2) << "the runs ended before the kills: the test needs a longer run";
  fs::remove_all(root);
}
