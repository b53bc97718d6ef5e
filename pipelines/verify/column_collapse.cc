// Granular column collapse against the quasi-2D experiments of Lube et al. (2005): deposit
// run-out (two ways) and final height at the wall, at four aspect ratios and three resolutions.
#include "pipelines/verify/column_collapse.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/log.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"

namespace geohazard::pipelines {

namespace {
constexpr double coarsest_dp = column_length / 10;  ///< level 0 [m]

/// The tank of column a: long enough for three times the fitted run-out and a spacing of
/// headroom over the column, both whole multiples of the coarsest spacing (so of every level's).
std::string tank(double a) {
  const double length =
      coarsest_dp * std::ceil((2 + 3 * lube_runout(a)) * column_length / coarsest_dp);
  const double height = a * column_length + coarsest_dp;
  std::ostringstream s;
  s.precision(17);
  s << "geometry.tank=0, 0, " << length << ", " << height;
  return s.str();
}
}  // namespace

double lube_runout(double a) { return a < 2.3 ? 1.2 * a : 1.9 * std::pow(a, 2.0 / 3.0); }

double lube_height(double a) { return a < 1.15 ? a : std::pow(a, 0.4); }

ColumnCollapseRun run_column_collapse(const VerifyOptions& options, double a, int level,
                                      const std::vector<std::string>& overrides,
                                      const std::string& scene) {
  const double dp = coarsest_dp / std::pow(2.0, level);
  const double H0 = a * column_length;
  std::ostringstream column, name;
  column.precision(17);
  column << "geometry.fluid=0, 0, " << column_length << ", " << H0;
  name << scene << "-a" << a << "-level" << level;
  const std::string scene_file = options.scenes_dir + "/" + scene + ".prm";
  double g = 0;
  {
    Scene probe(scene_file, {});
    g = probe.parameters().real("sph.gravity");
  }
  // Ten times the free-fall time scale sqrt(H0 / g): the deposits come to rest (the scene's
  // kinetic-energy stop) near four.
  std::vector<std::string> all = {setting("sph.dp", dp), column.str(), tank(a),
                                  setting("sph.end_time", 10 * std::sqrt(H0 / g))};
  all.insert(all.end(), overrides.begin(), overrides.end());
  const CaseRun run = run_case(options, scene_file, all, name.str());

  ColumnCollapseRun out;
  out.aspect = a;
  out.gravity = g;
  out.result = level_result(run, level, dp);
  out.end_time = run.result.time;
  out.termination = run.result.termination;
  // The deposit front, the furthest particle and the mass beyond the front as summary.csv
  // gives them (its last row is the final state; the front is two particles thick by the
  // default output.deposit_thickness).
  auto summary = [&](const std::string& column_name, bool last) {
    const auto c = std::find(run.summary_columns.begin(), run.summary_columns.end(), column_name);
    const auto& row = last ? run.summary.back() : run.summary.front();
    return row[std::distance(run.summary_columns.begin(), c)];
  };
  const double deposit = summary("deposit front [m]", true);
  const double furthest = summary("front position [m]", true);
  const double beyond = summary("mass beyond deposit front [kg/m]", true);
  const auto& ps = run.scene->sph_stage()->particles();
  const double* x = ps.data(sph::Field::position);
  const double* v = ps.data(sph::Field::velocity);
  const double* m = ps.data(sph::Field::mass);
  const double* rho = ps.data(sph::Field::density);
  double top = 0, mass = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    ++n;
    mass += m[i];
    out.volume += m[i] / rho[i];
    if (x[2 * i] < 2 * dp) top = std::max(top, x[2 * i + 1] + 0.5 * dp);
    out.max_speed = std::max(out.max_speed, std::hypot(v[2 * i], v[2 * i + 1]));
  }
  out.initial_height = std::floor(H0 / dp + 1e-9) * dp;
  // Particles that left the tank: the first summary row's count against the final state's.
  const auto initial = static_cast<std::size_t>(summary("particles", false));
  out.lost = initial > n ? initial - n : 0;
  out.runout = (deposit + 0.5 * dp - column_length) / column_length;
  out.furthest = (furthest + 0.5 * dp - column_length) / column_length;
  out.mass_beyond = mass > 0 ? beyond / mass : 0.0;
  out.wall_height = top / column_length;
  out.runout_error = out.runout / lube_runout(a) - 1;
  out.height_error = out.wall_height / lube_height(a) - 1;
  out.result.error = std::max(std::abs(out.runout_error), std::abs(out.height_error));
  out.result.passed = std::abs(out.runout_error) <= column_runout_target &&
                      std::abs(out.height_error) <= column_height_target && out.lost == 0;
  return out;
}

namespace {
int verify_columns(const VerifyOptions& options, const std::string& scene) {
  std::vector<std::vector<double>> rows;
  bool passed = true;
  for (const double a : column_aspects) {
    std::vector<ColumnCollapseRun> runs;
    for (int k = 0; k < options.levels; ++k) {
      runs.push_back(run_column_collapse(options, a, k, {}, scene));
      const ColumnCollapseRun& r = runs.back();
      // Second to third resolution (or the last two run).
      double change_deposit = std::nan(""), change_furthest = std::nan("");
      if (k > 0) {
        const ColumnCollapseRun& p = runs[k - 1];
        change_deposit = std::abs(r.runout - p.runout) / p.runout;
        change_furthest = std::abs(r.furthest - p.furthest) / p.furthest;
      }
      const bool top_kept = a > 0.7 || std::abs(r.wall_height * column_length / r.initial_height -
                                                1) <= column_top_target;
      const bool converged = k == 0 || (change_deposit <= column_convergence_target &&
                                        change_furthest <= column_convergence_target);
      const bool level_passed = r.result.passed && top_kept && converged;
      if (k == options.levels - 1) passed = passed && level_passed;
      rows.push_back({a,
                      double(k),
                      r.result.dp,
                      double(r.result.particles),
                      double(r.result.steps),
                      r.result.wall_seconds,
                      r.result.error,
                      r.runout,
                      lube_runout(a),
                      r.runout_error,
                      r.furthest,
                      r.mass_beyond,
                      r.wall_height,
                      lube_height(a),
                      r.height_error,
                      r.initial_height / column_length,
                      r.volume / (column_length * r.initial_height),
                      change_deposit,
                      change_furthest,
                      r.end_time,
                      r.max_speed,
                      double(r.lost),
                      level_passed ? 1.0 : 0.0});
      std::ostringstream m;
      m << "  " << scene << " a = " << a << " level " << k << ": dp = " << r.result.dp << " m, "
        << r.result.particles << " particles, " << r.result.steps << " steps, "
        << r.result.wall_seconds << " s, " << r.termination << " at " << r.end_time
        << " s: run-out " << r.runout << " (Lube " << lube_runout(a) << ", " << 100 * r.runout_error
        << " %), furthest particle " << r.furthest << ", " << 100 * r.mass_beyond
        << " % of the mass beyond the deposit front, wall height " << r.wall_height << " (Lube "
        << lube_height(a) << ", " << 100 * r.height_error << " %)";
      if (k > 0)
        m << ", change from the level before: deposit " << 100 * change_deposit << " %, furthest "
          << 100 * change_furthest << " %";
      if (r.lost > 0) m << "; " << r.lost << " particles left the tank";
      core::Log::info(m.str());
    }
  }
  write_table(options.output_dir + "/" + scene + ".csv",
              {"a",
               "level",
               "dp [m]",
               "particles",
               "steps",
               "wall [s]",
               "error (larger of the run-out and height errors)",
               "run-out (L_inf - L0)/L0 at the deposit front (2 particles thick)",
               "run-out Lube",
               "run-out error",
               "furthest particle (x_max - L0)/L0",
               "mass fraction beyond the deposit front",
               "wall height H_inf/L0",
               "wall height Lube",
               "wall height error",
               "initial height H0/L0",
               "volume at the end / L0 H0",
               "deposit front change from the level before",
               "furthest change from the level before",
               "end time [s]",
               "largest speed at the end [m/s]",
               "particles lost",
               "passed"},
              rows);
  return passed ? 0 : 1;
}
}  // namespace

int verify_column_collapse(const VerifyOptions& options) {
  return verify_columns(options, "column-collapse");
}

int verify_column_collapse_mu_i(const VerifyOptions& options) {
  return verify_columns(options, "column-collapse-mu-i");
}

}  // namespace geohazard::pipelines
