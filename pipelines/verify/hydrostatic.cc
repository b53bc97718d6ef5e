#include "pipelines/verify/hydrostatic.h"

#include <cmath>
#include <sstream>

#include "core/log.h"
#include "core/time_series.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"

namespace geohazard::pipelines {

namespace {
/// Target of the issue: within 1% below the top two particle layers.
constexpr double target = 0.01;
constexpr double depth = 1.0;  ///< water depth H of hydrostatic.prm [m]
}  // namespace

PressureError hydrostatic_error(const sph::ParticleSet& ps, double rho0, double g, double surface,
                                double H, double dp) {
  const double* x = ps.data(sph::Field::position);
  const double* p = ps.data(sph::Field::pressure);
  const int up = ps.dim() - 1;
  PressureError e;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    const double d = surface - x[ps.dim() * i + up];
    if (d < 2.0 * dp) continue;
    const double exact = rho0 * g * d;
    e.local = std::max(e.local, std::abs(p[i] - exact) / exact);
    e.of_bottom = std::max(e.of_bottom, std::abs(p[i] - exact) / (rho0 * g * H));
  }
  return e;
}

HydrostaticLevel run_hydrostatic_level(const VerifyOptions& options, int level) {
  const double dp = 0.05 / std::pow(2.0, level);
  const CaseRun run = run_case(options, options.scenes_dir + "/hydrostatic.prm", {setting("sph.dp", dp)},
                               "hydrostatic-level" + std::to_string(level));
  const sph::SphStage& stage = *run.scene->sph_stage();
  const auto& ps = stage.particles();
  const double rho0 = run.scene->parameters().real("sph.water.density");
  const double g = run.scene->parameters().real("sph.gravity");
  HydrostaticLevel out;
  const PressureError e = hydrostatic_error(ps, rho0, g, depth, depth, dp);
  out.result = level_result(run, level, dp);
  out.result.error = e.local;
  out.result.passed = e.local <= target;
  out.bottom_error = e.of_bottom;
  out.kinetic_energy = run.summary.back()[3];
  out.max_speed = run.summary.back()[5];
  // Left wall: the fluid pushes it towards -x with the hydrostatic thrust rho g H^2 / 2 [N/m].
  core::TimeSeries walls(run.output_dir + "/sph/walls.csv", {});
  walls.resume(1e300);
  const double thrust = 0.5 * rho0 * g * depth * depth;
  out.wall_force_error =
      walls.n_rows() ? std::abs(-walls.rows().back()[1] - thrust) / thrust : 1e300;
  return out;
}

int verify_hydrostatic(const VerifyOptions& options) {
  std::vector<LevelResult> levels;
  std::vector<std::vector<double>> rows;
  for (int k = 0; k < options.levels; ++k) {
    const HydrostaticLevel l = run_hydrostatic_level(options, k);
    levels.push_back(l.result);
    rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                    l.result.wall_seconds, l.result.error, l.bottom_error, l.max_speed,
                    l.wall_force_error, l.result.passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  hydrostatic level " << k << ": dp = " << l.result.dp << " m, " << l.result.particles
      << " particles, " << l.result.steps << " steps, " << l.result.wall_seconds
      << " s, max local error " << 100 * l.result.error << " %, error / (rho g H) "
      << 100 * l.bottom_error << " %, max speed " << l.max_speed << " m/s, wall thrust error "
      << 100 * l.wall_force_error << " %";
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/hydrostatic.csv",
              {"level", "dp [m]", "particles", "steps", "wall [s]",
               "error (max |p - rho g d|/(rho g d), d >= 2 dp)", "max |p - rho g d|/(rho g H)",
               "max speed at end [m/s]", "wall thrust error", "passed"},
              rows);
  return levels.back().passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
