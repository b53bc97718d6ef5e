#include "pipelines/verify/coupled_column.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/log.h"
#include "coupling/coupling_stage.h"
#include "fem_init/settings.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "sph/sph_stage.h"

namespace geohazard::pipelines {

namespace {
/// Targets of issue 19: mapped stress within 1 %, mass within 0.5 %, drift at rest below 2 %.
constexpr double stress_target = 0.01, mass_target = 0.005, drift_target = 0.02;
constexpr double height = 10.0, width = 1.0;  ///< the column of k0_column.geo [m]
}  // namespace

CoupledColumnLevel run_coupled_column_level(const VerifyOptions& options, int level) {
  const double dp = 0.25 / std::pow(2.0, level);
  const SceneRun run = run_scene_case(options, "coupled-k0-column.prm",
                                      {setting("sph.dp", dp), "fem.refinements=" + std::to_string(level)},
                                      "coupled-k0-column-level" + std::to_string(level));
  Scene& scene = *run.scene;
  CoupledColumnLevel out;
  out.wall_seconds_total = run.wall_seconds;
  const auto& prm = scene.parameters();
  const double g = prm.real("fem.gravity");
  const fem_init::MaterialProperties& soil = fem_init::read_settings(prm).materials.at(0);
  const double rho = soil.rho, K0 = soil.k0_value();
  const auto& seeded = scene.coupling_stage()->particles();
  double mass = 0, fem_mass = 0;
  for (double m : seeded.mass) mass += m;
  for (const auto& [id, m] : seeded.fem_mass) fem_mass += m;
  out.mass_error = std::abs(mass - fem_mass) / fem_mass;
  out.fem_mass_error = std::abs(fem_mass - rho * height * width) / (rho * height * width);
  std::map<std::int32_t, std::size_t> by_id;  // particle file index = SPH id
  for (std::size_t p = 0; p < seeded.size(); ++p) {
    const double sv = rho * g * (height - seeded.position[2 * p + 1]);
    const double* s = seeded.stress.data() + 6 * p;
    out.mapped_error = std::max({out.mapped_error, std::abs(s[1] + sv) / sv,
                                 std::abs(s[0] + K0 * sv) / (K0 * sv),
                                 std::abs(s[2] + K0 * sv) / (K0 * sv)});
  }
  const sph::SphStage& stage = *scene.sph_stage();
  const auto& ps = stage.particles();
  const double* s = ps.data(sph::Field::stress);
  const double* v = ps.data(sph::Field::velocity);
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    const std::size_t p = static_cast<std::size_t>(ps.id()[i]);
    const double d = height - seeded.position[2 * p + 1];
    out.speed_ratio = std::max(out.speed_ratio, std::hypot(v[2 * i], v[2 * i + 1]) / std::sqrt(g * height));
    if (d < 3 * dp) continue;
    for (int c = 0; c < 4; ++c)
      out.drift = std::max(out.drift, std::abs(s[6 * i + c] - seeded.stress[6 * p + c]) / (rho * g * d));
  }
  out.result.level = level;
  out.result.dp = dp;
  out.result.particles = ps.size();
  out.result.steps = stage.summary().rows().empty() ? 0 : static_cast<long>(stage.summary().rows().back()[1]);
  out.result.wall_seconds = out.wall_seconds_total;
  out.result.error = out.mapped_error;
  out.result.passed = out.mapped_error <= stress_target && out.mass_error <= mass_target &&
                      out.drift <= drift_target;
  return out;
}

int verify_coupled_column(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  bool passed = true;
  for (int k = 0; k < options.levels; ++k) {
    const CoupledColumnLevel l = run_coupled_column_level(options, k);
    passed = passed && l.result.passed;
    rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                    l.result.wall_seconds, l.result.error, l.mass_error, l.fem_mass_error, l.drift,
                    l.speed_ratio, l.result.passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  coupled-k0-column level " << k << ": dp = " << l.result.dp << " m, "
      << l.result.particles << " particles, " << l.result.wall_seconds
      << " s (fem + coupling + sph), mapped stress error " << l.mapped_error
      << ", mass error " << l.mass_error << ", drift at rest " << 100 * l.drift
      << " %, speed / sqrt(g H) " << l.speed_ratio;
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/coupled-k0-column.csv",
              {"level", "dp [m]", "particles", "steps", "wall [s]",
               "error (mapped stress, max relative)", "particle mass error", "FEM mass error",
               "drift at rest (d > 3 dp)", "max speed / sqrt(g H)", "passed"},
              rows);
  return passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
