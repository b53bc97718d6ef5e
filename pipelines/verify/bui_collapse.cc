#include "pipelines/verify/bui_collapse.h"

#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include "core/log.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"

namespace geohazard::pipelines {

namespace {
constexpr double reference_toe = 0.325;       ///< middle of the quoted 0.30-0.35 m [m] (check)
constexpr double target = 0.15;               ///< toe within 15 % (verification_cases.md)
constexpr double height = 0.1, length = 0.2;  ///< initial column [m]
constexpr double degree = M_PI / 180;

/// Initial positions of the soil particles by id [m].
using InitialPositions = std::map<std::int32_t, std::array<double, 2>>;

/// The failure line of BuiLevel::failure_angle for the particles in their present state [deg].
double failure_line(const sph::ParticleSet& ps, const InitialPositions& x0, double dp) {
  const double* x = ps.data(sph::Field::position);
  // In each initial row, the largest initial x of a particle that moved less than 0.05 H.
  std::map<long, double> edge;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    const auto& p0 = x0.at(ps.id()[i]);
    const double u = std::hypot(x[2 * i] - p0[0], x[2 * i + 1] - p0[1]);
    const long row = std::lround(p0[1] / dp - 0.5);
    if (u < 0.05 * height) edge[row] = std::max(edge.count(row) ? edge[row] : 0.0, p0[0]);
  }
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int n = 0;
  for (const auto& [row, xe] : edge) {
    const double y = (row + 0.5) * dp;
    if (y < 0.2 * height || y > 0.9 * height || xe >= length - dp) continue;
    sx += xe, sy += y, sxx += xe * xe, sxy += xe * y, ++n;
  }
  if (n < 2) return std::nan("");
  const double slope = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return std::atan(std::abs(slope)) / degree;
}

/// BuiLevel::largest_slope of a profile [deg].
double largest_surface_slope(const std::vector<double>& profile) {
  double largest = 0;
  for (std::size_t k = 0; k + bui_slope_window < profile.size(); ++k) {
    const double a = profile[k], b = profile[k + bui_slope_window];
    if (a > 0 && b > 0)
      largest = std::max(largest, std::abs(a - b) / (bui_slope_window * bui_profile_bin));
  }
  return std::atan(largest) / degree;
}
}  // namespace

double BuiLevel::failure_angle_at(double time) const {
  for (std::size_t k = 0; k < bui_failure_times.size() && k < failure_angles.size(); ++k)
    if (std::abs(bui_failure_times[k] - time) < 1e-9) return failure_angles[k];
  return std::nan("");
}

BuiLevel run_bui_level(const VerifyOptions& options, int level,
                       const std::vector<std::string>& overrides) {
  const double dp = 0.004 / std::pow(2.0, level);
  std::vector<std::string> all = {setting("sph.dp", dp)};
  all.insert(all.end(), overrides.begin(), overrides.end());
  const std::string scene_file = options.scenes_dir + "/bui-collapse.prm";
  InitialPositions x0;
  {
    Scene initial(scene_file, all);
    const auto& ps = initial.sph_stage()->particles();
    for (std::size_t i = 0; i < ps.size(); ++i)
      if (ps.kind()[i] == sph::Kind::fluid)
        x0[ps.id()[i]] = {ps.data(sph::Field::position)[2 * i],
                          ps.data(sph::Field::position)[2 * i + 1]};
  }
  BuiLevel out;
  const CaseRun run =
      run_case(options, scene_file, all, "bui-collapse-level" + std::to_string(level),
               bui_failure_times, [&](double, const sph::ParticleSet& ps) {
                 out.failure_angles.push_back(failure_line(ps, x0, dp));
               });
  // A run shorter than the last time leaves those times unmeasured.
  out.failure_angles.resize(bui_failure_times.size(), std::nan(""));
  const auto& ps = run.scene->sph_stage()->particles();
  const double* x = ps.data(sph::Field::position);
  out.profile.assign(bui_profile_bins, 0.0);
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    out.toe = std::max(out.toe, x[2 * i] + 0.5 * dp);
    const long bin = std::lround(std::floor(x[2 * i] / bui_profile_bin));
    if (bin >= 0 && bin < bui_profile_bins)
      out.profile[bin] = std::max(out.profile[bin], x[2 * i + 1] + 0.5 * dp);
    if (x[2 * i] < 0.02) out.wall_height = std::max(out.wall_height, x[2 * i + 1] + 0.5 * dp);
  }
  out.failure_angle = failure_line(ps, x0, dp);
  out.friction_angle = run.scene->parameters().real("sph.soil.friction_angle");
  out.largest_slope = largest_surface_slope(out.profile);
  out.admissible = out.largest_slope <= out.friction_angle;
  out.end_time = run.result.time;
  out.result = level_result(run, level, dp);
  out.result.error = std::abs(out.toe - reference_toe) / reference_toe;
  out.result.passed = out.result.error <= target;
  out.dt = run.result.initial_dt;
  return out;
}

int verify_bui_collapse(const VerifyOptions& options) {
  std::vector<LevelResult> levels;
  std::vector<std::vector<double>> rows;
  std::vector<std::vector<double>> profiles(bui_profile_bins);
  std::vector<std::string> profile_header = {"x [m]"};
  for (int b = 0; b < bui_profile_bins; ++b) profiles[b].push_back((b + 0.5) * bui_profile_bin);
  std::vector<std::vector<double>> history(bui_failure_times.size() + 1);
  std::vector<std::string> history_header = {"time [s]"};
  for (std::size_t t = 0; t < bui_failure_times.size(); ++t)
    history[t].push_back(bui_failure_times[t]);
  for (int k = 0; k < options.levels; ++k) {
    const BuiLevel l = run_bui_level(options, k);
    levels.push_back(l.result);
    std::ostringstream column;
    column << "height dp " << l.result.dp << " [m]";
    profile_header.push_back(column.str());
    for (int b = 0; b < bui_profile_bins; ++b) profiles[b].push_back(l.profile[b]);
    std::ostringstream line;
    line << "failure line dp " << l.result.dp << " [deg]";
    history_header.push_back(line.str());
    for (std::size_t t = 0; t < bui_failure_times.size(); ++t)
      history[t].push_back(l.failure_angles[t]);
    if (k == 0) history.back().push_back(l.end_time);
    history.back().push_back(l.failure_angle);
    rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                    l.result.wall_seconds, l.result.error, l.toe, l.wall_height, l.failure_angle,
                    l.dt, l.result.passed ? 1.0 : 0.0,
                    l.failure_angle_at(0.05), l.failure_angle_at(0.10), l.largest_slope,
                    l.friction_angle, l.admissible ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  bui-collapse level " << k << ": dp = " << l.result.dp << " m, " << l.result.particles
      << " particles, " << l.result.steps << " steps (dt " << l.dt << " s), "
      << l.result.wall_seconds << " s, toe " << l.toe << " m (error " << 100 * l.result.error
      << " %), height at the wall " << l.wall_height << " m, failure line " << l.failure_angle
      << " deg (";
    for (std::size_t t = 0; t < bui_failure_times.size(); ++t)
      m << (t ? ", " : "") << l.failure_angles[t] << " at " << bui_failure_times[t] << " s";
    m << "), largest surface slope " << l.largest_slope << " deg against phi = "
      << l.friction_angle << " deg (" << (l.admissible ? "admissible" : "not admissible") << ")";
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/bui-collapse.csv",
              {"level", "dp [m]", "particles", "steps", "wall [s]", "error (|toe - 0.325|/0.325)",
               "toe [m]", "height at wall [m]", "failure line [deg]", "dt [s]", "passed",
               "failure line at 0.05 s [deg]", "failure line at 0.10 s [deg]",
               "largest surface slope [deg]", "phi [deg]", "admissible (slope <= phi)"},
              rows);
  write_table(options.output_dir + "/bui-collapse-profile.csv", profile_header, profiles);
  write_table(options.output_dir + "/bui-collapse-failure-line.csv", history_header, history);
  return levels.back().passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
