#pragma once
/// Shared pieces of the verification drivers: run a scene at a resolution into a scratch
/// directory and write a case table.

#include <array>
#include <functional>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "pipelines/verify/verification.h"
#include "sph/sph_stage.h"

namespace geohazard::pipelines {

class Scene;

/// Result of one resolution of a scene.
struct CaseRun {
  sph::StageResult result;
  std::vector<std::vector<double>> summary;  ///< rows of summary.csv
  std::vector<std::string> summary_columns;
  std::string output_dir;                    ///< where the run wrote its files
  std::shared_ptr<Scene> scene;              ///< the scene, holding the final particle state
};

/// Result of one FEM-stage run of a scene.
struct FemCaseRun {
  nlohmann::ordered_json record;  ///< the fem stage's record of run.json
  std::string output_dir;         ///< where the run wrote its files (fem/ below it)
  std::shared_ptr<Scene> scene;   ///< the scene, holding the stage with its fields
};

/// Runs the SPH stage of scene_file with overrides into a fresh directory under
/// options.output_dir/runs/, with options.threads OpenMP threads; observer, if given, sees the
/// particles at observe_times [s] of the run (sph::SphStage::observe); setup, if given, gets
/// the stage before the run (an observer that reads every body captures it there).
CaseRun run_case(const VerifyOptions& options, const std::string& scene_file,
                 const std::vector<std::string>& overrides, const std::string& run_name,
                 std::vector<double> observe_times = {}, sph::SphStage::Observer observer = {},
                 const std::function<void(sph::SphStage&)>& setup = {});

/// Result of a run of every stage of a scene (fem, coupling, sph), as `geohazard run` does it.
struct SceneRun {
  std::shared_ptr<Scene> scene;  ///< the scene, holding each stage with its final state
  std::string output_dir;        ///< where the run wrote its files
  double wall_seconds = 0;       ///< all stages [s]
  int status = 0;                ///< exit status of Scene::run
};

/// Runs every stage of scene_file (relative to options.scenes_dir) with overrides into a fresh
/// directory options.output_dir/runs/run_name, with options.threads threads and no progress line.
SceneRun run_scene_case(const VerifyOptions& options, const std::string& scene_file,
                        const std::vector<std::string>& overrides, const std::string& run_name);

/// Runs the FEM stage of scene_file (relative to options.scenes_dir) with overrides into a
/// fresh directory options.output_dir/runs/run_name, with options.threads OpenMP threads.
FemCaseRun run_fem_case(const VerifyOptions& options, const std::string& scene_file,
                        const std::vector<std::string>& overrides, const std::string& run_name);

/// The level, dp, particle count (moving and wall), steps and loop wall time of one run; the
/// case sets error and passed.
LevelResult level_result(const CaseRun& run, int level, double dp);

/// The override "key=value" with the value in full precision (17 significant digits), as
/// Scene takes it.
std::string setting(const std::string& key, double value);

/// Writes rows as CSV with the header; values are written with 8 significant digits.
void write_table(const std::string& path, const std::vector<std::string>& header,
                 const std::vector<std::vector<double>>& rows);

/// Points x, z of the FEM stage's fem/phreatic_line.csv under a run's output directory.
std::vector<std::array<double, 2>> read_phreatic_line(const std::string& output_dir);

/// Linear interpolation of y(x) on sorted x; NaN outside the range.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at);

/// Observed order of convergence between the errors of successive levels (dp halving).
std::vector<double> convergence_orders(const std::vector<LevelResult>& levels);

/// Writes LevelResult rows (level, dp, particles, steps, wall s, error, passed).
void write_level_table(const std::string& path, const std::vector<LevelResult>& levels,
                       const std::string& error_name);

}  // namespace geohazard::pipelines
