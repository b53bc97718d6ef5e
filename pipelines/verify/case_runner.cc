#include "pipelines/verify/case_runner.h"

#include <omp.h>

#include <cmath>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <utility>

#include "core/files.h"
#include "fem_init/fem_stage.h"
#include "pipelines/scene.h"

namespace fs = std::filesystem;

namespace geohazard::pipelines {

namespace {
/// An empty options.output_dir/runs/run_name, and the thread count of the options.
std::string prepare_run(const VerifyOptions& options, const std::string& run_name) {
  const std::string dir = options.output_dir + "/runs/" + run_name;
  std::error_code ec;
  fs::remove_all(dir, ec);
  fs::create_directories(dir);
  if (options.threads > 0) omp_set_num_threads(options.threads);
  return dir;
}
}  // namespace

CaseRun run_case(const VerifyOptions& options, const std::string& scene_file,
                 const std::vector<std::string>& overrides, const std::string& run_name,
                 std::vector<double> observe_times, sph::SphStage::Observer observer,
                 const std::function<void(sph::SphStage&)>& setup) {
  CaseRun out;
  out.scene = std::make_shared<Scene>(scene_file, overrides);
  Scene& scene = *out.scene;
  out.output_dir = prepare_run(options, run_name);
  sph::SphStage* stage = scene.sph_stage();
  stage->set_progress(false);
  if (observer) stage->observe(std::move(observe_times), std::move(observer));
  if (setup) setup(*stage);
  out.result = stage->run(out.output_dir);
  out.summary = stage->summary().rows();
  out.summary_columns = stage->summary().columns();
  return out;
}

SceneRun run_scene_case(const VerifyOptions& options, const std::string& scene_file,
                        const std::vector<std::string>& overrides, const std::string& run_name) {
  SceneRun out;
  out.scene = std::make_shared<Scene>(options.scenes_dir + "/" + scene_file, overrides);
  out.output_dir = options.output_dir + "/runs/" + run_name;
  std::error_code ec;
  fs::remove_all(out.output_dir, ec);  // Scene::run creates it (and refuses a used one)
  RunOptions run;
  run.output_dir = out.output_dir;
  run.threads = options.threads;
  run.progress = false;
  run.plots = options.plots;
  const auto t0 = std::chrono::steady_clock::now();
  out.status = out.scene->run(run);
  out.wall_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

FemCaseRun run_fem_case(const VerifyOptions& options, const std::string& scene_file,
                        const std::vector<std::string>& overrides, const std::string& run_name) {
  FemCaseRun out;
  out.scene = std::make_shared<Scene>(options.scenes_dir + "/" + scene_file, overrides);
  out.output_dir = prepare_run(options, run_name);
  out.record = out.scene->fem_stage()->run(out.output_dir);
  return out;
}

std::string setting(const std::string& key, double value) {
  std::ostringstream s;
  s.precision(17);
  s << key << "=" << value;
  return s.str();
}

LevelResult level_result(const CaseRun& run, int level, double dp) {
  LevelResult r;
  r.level = level;
  r.dp = dp;
  r.particles = run.result.n_fluid + run.result.n_wall;
  r.steps = run.result.steps;
  r.wall_seconds = run.result.wall_seconds;
  return r;
}

void write_table(const std::string& path, const std::vector<std::string>& header,
                 const std::vector<std::vector<double>>& rows) {
  std::ostringstream s;
  // Column names with commas are quoted (RFC 4180) so that CSV readers keep them whole.
  for (std::size_t c = 0; c < header.size(); ++c) {
    const bool quote = header[c].find(',') != std::string::npos;
    s << (c ? "," : "") << (quote ? "\"" : "") << header[c] << (quote ? "\"" : "");
  }
  s << '\n' << std::setprecision(8);
  for (const auto& r : rows) {
    for (std::size_t c = 0; c < r.size(); ++c) s << (c ? "," : "") << r[c];
    s << '\n';
  }
  core::write_file_atomically(path, s.str());
}

std::vector<std::array<double, 2>> read_phreatic_line(const std::string& output_dir) {
  std::ifstream in(output_dir + "/fem/phreatic_line.csv");
  std::vector<std::array<double, 2>> points;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'x') continue;
    std::istringstream s(line);
    std::array<double, 2> p{};
    char comma = 0;
    if (s >> p[0] >> comma >> p[1]) points.push_back(p);
  }
  return points;
}

double interpolate(const std::vector<double>& x, const std::vector<double>& y, double at) {
  if (x.empty() || at < x.front() || at > x.back()) return std::nan("");
  for (std::size_t k = 1; k < x.size(); ++k)
    if (at <= x[k]) {
      const double f = (at - x[k - 1]) / std::max(x[k] - x[k - 1], 1e-300);
      return y[k - 1] + f * (y[k] - y[k - 1]);
    }
  return y.back();
}

std::vector<double> convergence_orders(const std::vector<LevelResult>& levels) {
  std::vector<double> p;
  for (std::size_t k = 1; k < levels.size(); ++k)
    p.push_back(std::log(levels[k - 1].error / levels[k].error) /
                std::log(levels[k - 1].dp / levels[k].dp));
  return p;
}

void write_level_table(const std::string& path, const std::vector<LevelResult>& levels,
                       const std::string& error_name) {
  std::vector<std::vector<double>> rows;
  for (const auto& l : levels)
    rows.push_back({double(l.level), l.dp, double(l.particles), double(l.steps), l.wall_seconds,
                    l.error, l.passed ? 1.0 : 0.0});
  write_table(path, {"level", "dp [m]", "particles", "steps", "wall [s]", error_name, "passed"},
              rows);
}

}  // namespace geohazard::pipelines
