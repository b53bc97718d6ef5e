// Bitwise reproducibility of the SPH stage: the same scene gives identical particles with 1 and
// 2 threads, and a run restarted from any of its checkpoints ends in the identical state.
#include <gtest/gtest.h>
#include <unistd.h>
#include <omp.h>

#include <cstring>
#include <memory>
#include <filesystem>

#include "pipelines/scene.h"
#include "sph/sph_stage.h"

using namespace geohazard;

namespace {
const std::string scene_file = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/dam-break.prm";
const std::vector<std::string> coarse = {"sph.dp=0.05", "sph.end_time=0.3",
                                         "output.visual_interval=0.1",
                                         "output.checkpoint_steps=400",
                                         "output.checkpoints_kept=100",
                                         "sph.min_particles_per_thread=100"};

std::string fresh_dir(const std::string& name) {
  const std::string dir = testing::TempDir() + "/determinism-" + std::to_string(getpid()) + "-" + name;
  std::filesystem::remove_all(dir);
  return dir;
}

/// Runs scene `file` with the settings on `threads` threads into dir (from a checkpoint if
/// restart is given) and returns the scene, holding the final state.
std::unique_ptr<pipelines::Scene> run_scene(const std::string& file,
                                            const std::vector<std::string>& set, int threads,
                                            const std::string& dir, const std::string& restart) {
  auto scene = std::make_unique<pipelines::Scene>(file, set);
  pipelines::RunOptions options;
  options.output_dir = dir;
  options.threads = threads;
  options.progress = false;
  options.restart_file = restart;
  EXPECT_EQ(scene->run(options), 0);
  return scene;
}

/// Runs the dam break and returns a copy of the final particle state.
sph::ParticleSet run(int threads, const std::string& dir, const std::string& restart = "") {
  return run_scene(scene_file, coarse, threads, dir, restart)->sph_stage()->particles();
}

void expect_identical(const sph::ParticleSet& a, const sph::ParticleSet& b) {
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.n_active(), b.n_active());
  for (sph::Field f : {sph::Field::position, sph::Field::velocity, sph::Field::density,
                       sph::Field::acceleration}) {
    const auto& va = a.vector(f);
    const auto& vb = b.vector(f);
    ASSERT_EQ(va.size(), vb.size());
    EXPECT_EQ(std::memcmp(va.data(), vb.data(), va.size() * sizeof(double)), 0)
        << "field " << sph::field_info(f).name << " differs";
  }
  EXPECT_EQ(a.id_vector(), b.id_vector());
}
}  // namespace

namespace {
/// The Bui collapse (Drucker-Prager, artificial stress) at dp = 0.01 m with the given walls,
/// run on two threads, on one, and restarted from its first checkpoint: bitwise the same.
void expect_soil_runs_identical(const std::string& wall_condition, const std::string& tag,
                                const std::vector<std::string>& extra = {}) {
  const std::string soil = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/bui-collapse.prm";
  std::vector<std::string> set = {"sph.dp=0.01",
                                  "sph.end_time=0.05",
                                  "output.visual_interval=0.05",
                                  "output.checkpoint_steps=200",
                                  "output.checkpoints_kept=100",
                                  "sph.min_particles_per_thread=100",
                                  "sph.soil.wall_condition=" + wall_condition};
  set.insert(set.end(), extra.begin(), extra.end());
  auto run_soil = [&](int threads, const std::string& dir, const std::string& restart) {
    return run_scene(soil, set, threads, dir, restart)->sph_stage()->particles();
  };
  const std::string dir = fresh_dir(tag + "-t2");
  const auto two = run_soil(2, dir, "");
  const auto one = run_soil(1, fresh_dir(tag + "-t1"), "");
  expect_identical(one, two);
  for (sph::Field f : {sph::Field::stress, sph::Field::plastic_strain}) {
    EXPECT_EQ(std::memcmp(one.vector(f).data(), two.vector(f).data(),
                          one.vector(f).size() * sizeof(double)), 0) << sph::field_info(f).name;
  }
  std::vector<std::string> checkpoints;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/state"))
    checkpoints.push_back(e.path().string());
  std::sort(checkpoints.begin(), checkpoints.end());
  ASSERT_GE(checkpoints.size(), 2u);
  const std::string copy = fresh_dir(tag + "-restart");
  std::filesystem::copy(dir, copy, std::filesystem::copy_options::recursive);
  const auto restarted = run_soil(
      1, copy, copy + "/state/" + std::filesystem::path(checkpoints.front()).filename().string());
  expect_identical(two, restarted);
  EXPECT_EQ(std::memcmp(two.vector(sph::Field::stress).data(),
                        restarted.vector(sph::Field::stress).data(),
                        two.vector(sph::Field::stress).size() * sizeof(double)), 0);
}
}  // namespace

TEST(Determinism, SoilOneAndTwoThreadsAndRestartGiveBitwiseIdenticalParticles) {
  expect_soil_runs_identical("no_slip", "soil");
}

TEST(Determinism, SoilFreeSlipWallsOneAndTwoThreadsAndRestartGiveBitwiseIdenticalParticles) {
  // Free-slip walls lend the soil velocity at their mirror images (image neighbour lists).
  expect_soil_runs_identical("free_slip", "soil-free-slip");
}

TEST(Determinism, SoilFrictionWallsOneAndTwoThreadsAndRestartGiveBitwiseIdenticalParticles) {
  // Friction walls: the per-wall-particle passes and the relaxed normal force, which a restart
  // reads back from the checkpoint (Field::wall_normal_force).
  expect_soil_runs_identical("friction", "soil-friction", {"sph.soil.wall_friction_time=0.01"});
}

TEST(Determinism, OneAndTwoThreadsGiveBitwiseIdenticalParticles) {
  const auto one = run(1, fresh_dir("t1"));
  const auto two = run(2, fresh_dir("t2"));
  expect_identical(one, two);
}

TEST(Determinism, RestartFromEveryCheckpointContinuesExactly) {
  const std::string dir = fresh_dir("full");
  const auto full = run(2, dir);
  std::vector<std::string> checkpoints;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/state"))
    checkpoints.push_back(e.path().string());
  std::sort(checkpoints.begin(), checkpoints.end());
  ASSERT_GE(checkpoints.size(), 3u);
  for (std::size_t k = 0; k + 1 < checkpoints.size(); ++k) {
    // Restart in a copy of the output so that the first run's files stay as they are.
    const std::string copy = fresh_dir("restart" + std::to_string(k));
    std::filesystem::copy(dir, copy, std::filesystem::copy_options::recursive);
    const std::string file = copy + "/state/" + std::filesystem::path(checkpoints[k]).filename().string();
    const auto restarted = run(k % 2 + 1, copy, file);
    expect_identical(full, restarted);
  }
}

TEST(Determinism, TwoBodiesOneAndTwoThreadsAndRestartGiveBitwiseIdenticalParticles) {
  // The slide into water past its impact: two bodies with their cross lists and the water:soil
  // pair terms, on two threads, on one, and restarted from its first checkpoint (which holds
  // both bodies).
  const std::string file =
      std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/slide-into-water.prm";
  const std::vector<std::string> set = {"sph.dp=0.02", "sph.end_time=0.62",
                                        "output.visual_interval=0.62",
                                        "output.checkpoint_steps=3000",
                                        "output.checkpoints_kept=100",
                                        "sph.min_particles_per_thread=100"};
  struct Bodies {
    sph::ParticleSet soil, water;
  };
  auto run_bodies = [&](int threads, const std::string& dir, const std::string& restart) {
    const auto scene = run_scene(file, set, threads, dir, restart);
    const auto& stage = *scene->sph_stage();
    EXPECT_EQ(stage.n_bodies(), 2u);
    return Bodies{stage.particles(0), stage.particles(1)};
  };
  const std::string dir = fresh_dir("bodies-t2");
  const Bodies two = run_bodies(2, dir, "");
  const Bodies one = run_bodies(1, fresh_dir("bodies-t1"), "");
  expect_identical(one.soil, two.soil);
  expect_identical(one.water, two.water);
  EXPECT_EQ(std::memcmp(one.soil.vector(sph::Field::stress).data(),
                        two.soil.vector(sph::Field::stress).data(),
                        one.soil.vector(sph::Field::stress).size() * sizeof(double)), 0);
  // The slide has entered the water by the end (its lowest particle below the still level).
  double lowest = 1e300;
  for (std::size_t i = 0; i < two.soil.n_active(); ++i)
    if (two.soil.kind()[i] == sph::Kind::fluid)
      lowest = std::min(lowest, two.soil.data(sph::Field::position)[2 * i + 1]);
  EXPECT_LT(lowest, 0.3);
  std::vector<std::string> checkpoints;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/state"))
    checkpoints.push_back(e.path().string());
  std::sort(checkpoints.begin(), checkpoints.end());
  ASSERT_GE(checkpoints.size(), 2u);
  const std::string copy = fresh_dir("bodies-restart");
  std::filesystem::copy(dir, copy, std::filesystem::copy_options::recursive);
  const Bodies restarted = run_bodies(
      1, copy, copy + "/state/" + std::filesystem::path(checkpoints.front()).filename().string());
  expect_identical(two.soil, restarted.soil);
  expect_identical(two.water, restarted.water);
}
