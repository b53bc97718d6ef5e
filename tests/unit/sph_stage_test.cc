// SphStage::observe: a driver sees the particles at requested times of one run, in the state
// the visual files hold, without changing the run; a restart skips the times already passed.
#include "sph/sph_stage.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <vtkDataArray.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkSmartPointer.h>
#include <vtkXMLPolyDataReader.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <vector>

#include "pipelines/scene.h"

using namespace geohazard;

namespace {
const std::string scene_file =
    std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/dam-break.prm";
const std::vector<std::string> coarse = {
    "sph.dp=0.05", "sph.end_time=0.3", "output.visual_interval=0.1", "output.checkpoint_steps=400",
    "output.checkpoints_kept=100"};

std::string fresh_dir(const std::string& name) {
  const std::string dir =
      testing::TempDir() + "/sph-stage-" + std::to_string(getpid()) + "-" + name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

/// Positions of the fluid particles by id [m].
using Positions = std::map<std::int32_t, std::vector<double>>;

Positions fluid_positions(const sph::ParticleSet& ps) {
  Positions out;
  const int dim = ps.dim();
  for (std::size_t i = 0; i < ps.n_active(); ++i)
    if (ps.kind()[i] == sph::Kind::fluid)
      out[ps.id()[i]] = {ps.data(sph::Field::position) + dim * i,
                         ps.data(sph::Field::position) + dim * (i + 1)};
  return out;
}

Positions visual_file_positions(const std::string& path) {
  auto reader = vtkSmartPointer<vtkXMLPolyDataReader>::New();
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* poly = reader->GetOutput();
  vtkDataArray* id = poly->GetPointData()->GetArray("id [-]");
  Positions out;
  for (vtkIdType k = 0; k < poly->GetNumberOfPoints(); ++k) {
    double x[3];
    poly->GetPoint(k, x);
    out[static_cast<std::int32_t>(id->GetTuple1(k))] = {x[0], x[1]};
  }
  return out;
}

struct Observed {
  std::vector<double> times;
  std::vector<Positions> states;
};

/// Runs the coarse dam break observing at times; restart continues from a checkpoint.
sph::ParticleSet run(const std::string& dir, Observed* observed, std::vector<double> times = {},
                     const std::string& restart = "") {
  pipelines::Scene scene(scene_file, coarse);
  sph::SphStage& stage = *scene.sph_stage();
  stage.set_progress(false);
  if (observed)
    stage.observe(std::move(times), [observed](double t, const sph::ParticleSet& ps) {
      observed->times.push_back(t);
      observed->states.push_back(fluid_positions(ps));
    });
  stage.run(dir, restart);
  return stage.particles();
}
}  // namespace

TEST(SphStageObserver, SeesEachTimeOnceInTheStateOfTheVisualFileAndLeavesTheRunUnchanged) {
  const std::string plain_dir = fresh_dir("plain");
  const auto plain = run(plain_dir, nullptr);
  Observed seen;
  const std::string dir = fresh_dir("observed");
  const auto observed = run(dir, &seen, {0.2, 0, 0.1});  // any order: sorted by observe()
  EXPECT_EQ(seen.times, (std::vector<double>{0, 0.1, 0.2}));
  ASSERT_EQ(seen.states.size(), 3u);
  // The state at each time is the one of the visual file written at that time.
  for (std::size_t k = 0; k < 3; ++k) {
    char name[64];
    std::snprintf(name, sizeof name, "/sph/particles_%06zu.vtp", k);
    const Positions file = visual_file_positions(dir + name);
    ASSERT_EQ(file.size(), seen.states[k].size()) << "t = " << seen.times[k];
    for (const auto& [id, x] : seen.states[k])
      for (int d = 0; d < 2; ++d) ASSERT_EQ(file.at(id)[d], x[d]) << "id " << id;
  }
  // Observing does not change the run: bitwise the same final particles.
  const auto& a = plain.vector(sph::Field::position);
  const auto& b = observed.vector(sph::Field::position);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0);
}

TEST(SphStageObserver, RestartSkipsTheTimesAlreadyPassed) {
  const std::string dir = fresh_dir("full");
  run(dir, nullptr);
  std::vector<std::string> checkpoints;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/state"))
    checkpoints.push_back(e.path().string());
  std::sort(checkpoints.begin(), checkpoints.end());
  ASSERT_GE(checkpoints.size(), 2u);
  const std::string copy = fresh_dir("restart");
  std::filesystem::copy(
      dir, copy,
      std::filesystem::copy_options::recursive | std::filesystem::copy_options::overwrite_existing);
  const std::string file =
      copy + "/state/" + std::filesystem::path(checkpoints.front()).filename().string();
  Observed seen;
  run(copy, &seen, {0, 0.29}, file);
  // The first checkpoint (step 400) lies after t = 0 and before 0.29 s.
  EXPECT_EQ(seen.times, (std::vector<double>{0.29}));
}

TEST(SphStageWarnings, RemovalsAreReportedOncePerVisualIntervalWithTheRunningTotal) {
  // The dam break with its right face open: water runs out of the domain over many steps.
  pipelines::Scene scene(scene_file, {"sph.dp=0.05", "sph.end_time=1.5", "geometry.walls=left,bottom",
                                      "geometry.open_margin=0.05", "output.visual_interval=0.5",
                                      "output.checkpoint_wall_seconds=0"});
  sph::SphStage& stage = *scene.sph_stage();
  stage.set_progress(false);
  stage.run(fresh_dir("removals"));
  const auto report = stage.report();
  const long removed = report["particles removed"].get<long>();
  ASSERT_GT(removed, 10) << "the scene must lose particles over several steps";
  std::vector<std::string> lines;
  for (const auto& w : report["warnings"]) {
    const std::string text = w.get<std::string>();
    if (text.find("left the domain") != std::string::npos) lines.push_back(text);
  }
  // Visual files at 0, 0.5, 1.0 and 1.5 s: at most one line for each of the three intervals.
  ASSERT_GE(lines.size(), 1u);
  EXPECT_LE(lines.size(), 3u);
  // The last line carries the running total.
  EXPECT_NE(lines.back().find("(" + std::to_string(removed) + " in all)"), std::string::npos)
      << lines.back();
}
