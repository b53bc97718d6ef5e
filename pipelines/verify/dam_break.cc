#include "pipelines/verify/dam_break.h"

#include <cmath>
#include <sstream>

#include "core/log.h"
#include "core/time_series.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"

namespace geohazard::pipelines {

namespace {
/// Target of the issue at the finest level: front within 5% for 1 <= T <= 3.
constexpr double target = 0.05;
}  // namespace

const DamBreakSetup& martin_moyce() {
  static const DamBreakSetup s{
      "martin-moyce", "martin-moyce.prm", 0.05715,
      {0.41, 0.84, 1.19, 1.43, 1.63, 1.83, 1.98, 2.20, 2.32, 2.51, 2.65, 2.83, 2.98, 3.11, 3.33},
      {1.11, 1.22, 1.44, 1.67, 1.89, 2.11, 2.33, 2.56, 2.78, 3.00, 3.22, 3.44, 3.67, 3.89, 4.11},
      {0.56, 0.77, 0.93, 1.08, 1.28, 1.46, 1.66, 1.84, 2.00, 2.21, 2.45, 2.70, 3.06, 3.44, 4.20,
       5.25, 7.40},
      {0.94, 0.89, 0.83, 0.78, 0.72, 0.67, 0.61, 0.56, 0.50, 0.44, 0.39, 0.33, 0.28, 0.22, 0.17,
       0.11, 0.06}};
  return s;
}

const DamBreakSetup& koshizuka_oka() {
  static const DamBreakSetup s{"koshizuka-oka", "koshizuka-oka.prm", 0.146,
                               {0, 0.381, 0.769, 1.153, 1.537, 1.935, 2.323, 2.719, 3.096},
                               {1.000, 1.111, 1.252, 1.505, 1.892, 2.241, 2.615, 3.003, 3.624},
                               {},
                               {}};
  return s;
}

DamBreakLevel run_dam_break_level(const VerifyOptions& options, const DamBreakSetup& setup,
                                  int level) {
  const double dp = setup.a / (20.0 * std::pow(2.0, level));
  std::vector<std::string> overrides{setting("sph.dp", dp)};
  // A level gauge on the first column of particles at the back wall.
  if (!setup.tau.empty()) overrides.push_back(setting("probes.gauges", 0.5 * dp));
  const CaseRun run = run_case(options, options.scenes_dir + "/" + setup.scene, overrides,
                               setup.name + "-level" + std::to_string(level));
  DamBreakLevel out;
  const double g = run.scene->parameters().real("sph.gravity");
  const double t_scale = std::sqrt(2.0 * g / setup.a);
  for (const auto& row : run.summary) {
    out.T.push_back(row[0] * t_scale);
    // The front of the fluid lies half a spacing past the last particle centre.
    out.Z.push_back((row[4] + 0.5 * dp) / setup.a);
  }
  double worst = 0, sum = 0;
  int n = 0;
  for (std::size_t k = 0; k < setup.T.size(); ++k) {
    if (setup.T[k] < 1.0 || setup.T[k] > 3.0) continue;
    const double z = interpolate(out.T, out.Z, setup.T[k]);
    const double e = std::abs(z - setup.Z[k]) / setup.Z[k];
    worst = std::max(worst, std::isnan(e) ? 1e300 : e);
    sum += e;
    ++n;
  }
  out.residual_error = std::nan("");
  if (!setup.tau.empty()) {
    core::TimeSeries gauges(run.output_dir + "/sph/gauges.csv", {});
    gauges.resume(1e300);
    const double tau_scale = std::sqrt(g / setup.a);
    for (const auto& row : gauges.rows()) {
      out.tau.push_back(row[0] * tau_scale);
      out.H.push_back(row[1] / (2 * setup.a));
    }
    double worst_h = 0;
    for (std::size_t k = 0; k < setup.tau.size(); ++k) {
      if (out.tau.empty() || setup.tau[k] > out.tau.back()) continue;
      const double e = std::abs(interpolate(out.tau, out.H, setup.tau[k]) - setup.H[k]) / setup.H[k];
      worst_h = std::max(worst_h, std::isnan(e) ? 1e300 : e);
    }
    out.residual_error = worst_h;
  }
  out.result = level_result(run, level, dp);
  out.result.error = worst;
  out.result.passed = worst <= target;
  out.mean_error = n ? sum / n : 0;
  return out;
}

int verify_dam_break(const VerifyOptions& options) {
  std::vector<std::vector<double>> table, curves, residual;
  int status = 0;
  int setup_index = 0;
  for (const DamBreakSetup* setup : {&martin_moyce(), &koshizuka_oka()}) {
    std::vector<LevelResult> levels;
    for (int k = 0; k < options.levels; ++k) {
      const DamBreakLevel l = run_dam_break_level(options, *setup, k);
      levels.push_back(l.result);
      table.push_back({double(setup_index), double(k), l.result.dp, double(l.result.particles),
                       double(l.result.steps), l.result.wall_seconds, l.result.error,
                       l.mean_error, l.result.passed ? 1.0 : 0.0, l.residual_error});
      for (std::size_t i = 0; i < l.tau.size(); ++i)
        residual.push_back({double(k), l.tau[i], l.H[i]});
      for (std::size_t i = 0; i < l.T.size(); ++i)
        curves.push_back({double(setup_index), double(k), l.T[i], l.Z[i]});
      std::ostringstream m;
      m << "  " << setup->name << " level " << k << ": dp = " << l.result.dp << " m, "
        << l.result.particles << " particles, " << l.result.steps << " steps, "
        << l.result.wall_seconds << " s, max error " << 100 * l.result.error << " %, mean "
        << 100 * l.mean_error << " %";
      if (!std::isnan(l.residual_error))
        m << ", residual height max error " << 100 * l.residual_error << " %";
      core::Log::info(m.str());
    }
    const auto orders = convergence_orders(levels);
    for (std::size_t k = 0; k < orders.size(); ++k)
      core::Log::info("  " + setup->name + " observed order between levels " + std::to_string(k) +
                      " and " + std::to_string(k + 1) + ": " + std::to_string(orders[k]));
    if (!levels.back().passed) status = 1;
    ++setup_index;
  }
  write_table(options.output_dir + "/dam-break.csv",
              {"setup (0 Martin-Moyce, 1 Koshizuka-Oka)", "level", "dp [m]", "particles", "steps",
               "wall [s]", "error (max rel. front, 1<=T<=3)", "mean rel. error", "passed",
               "residual height error (max rel.)"},
              table);
  // Martin & Moyce's residual height at the back wall; level -1 holds the measured points.
  for (std::size_t k = 0; k < martin_moyce().tau.size(); ++k)
    residual.push_back({-1.0, martin_moyce().tau[k], martin_moyce().H[k]});
  write_table(options.output_dir + "/dam-break-residual.csv",
              {"level (-1 experiment)", "tau = t sqrt(g/a)", "H = h/(2a)"}, residual);
  write_table(options.output_dir + "/dam-break-fronts.csv",
              {"setup", "level", "T = t sqrt(2g/a)", "Z = x_front/a"}, curves);
  std::vector<std::vector<double>> experiment;
  for (const DamBreakSetup* setup : {&martin_moyce(), &koshizuka_oka()})
    for (std::size_t k = 0; k < setup->T.size(); ++k)
      experiment.push_back({setup == &martin_moyce() ? 0.0 : 1.0, setup->T[k], setup->Z[k]});
  write_table(options.output_dir + "/dam-break-experiments.csv", {"setup", "T", "Z"}, experiment);
  return status;
}

}  // namespace geohazard::pipelines
