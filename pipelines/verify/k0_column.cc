#include "pipelines/verify/k0_column.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/log.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"

namespace geohazard::pipelines {

namespace {
/// Target of the issue: stresses within 2 % below the top three particle layers.
constexpr double target = 0.02;
constexpr double height = 1.0;  ///< column height H of k0-column.prm [m]
constexpr double width = 0.2;   ///< column width of k0-column.prm [m]
constexpr double cover_height = 0.5;  ///< H_1 of k0-layers.prm [m]
/// Target of issue 18 for the two-layer column: 1 % in each layer.
constexpr double layers_target = 0.01;

/// The initial height of every moving particle by id, from the scene as built.
std::map<std::int32_t, double> initial_heights(Scene& scene) {
  std::map<std::int32_t, double> y0;
  const auto& ps = scene.sph_stage()->particles();
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind()[i] == sph::Kind::fluid) y0[ps.id()[i]] = ps.data(sph::Field::position)[2 * i + 1];
  return y0;
}
}  // namespace

K0Level run_k0_level(const VerifyOptions& options, int level) {
  const double dp = 0.05 / std::pow(2.0, level);
  const std::string set_dp = setting("sph.dp", dp);
  const std::string scene_file = options.scenes_dir + "/k0-column.prm";
  Scene initial(scene_file, {set_dp});
  const std::map<std::int32_t, double> y0 = initial_heights(initial);
  const CaseRun run = run_case(options, scene_file, {set_dp}, "k0-column-level" + std::to_string(level));
  const auto& prm = run.scene->parameters();
  const double rho = prm.real("sph.soil.density"), g = prm.real("sph.gravity");
  const double E = prm.real("sph.soil.youngs_modulus"), nu = prm.real("sph.soil.poisson_ratio");
  const double K0 = nu / (1 - nu);
  const double M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  const auto& ps = run.scene->sph_stage()->particles();
  const double* x = ps.data(sph::Field::position);
  const double* s = ps.data(sph::Field::stress);
  K0Level out;
  double settlement = 0, settlement_exact = 0;
  int n_top = 0;
  out.profile.resize(static_cast<std::size_t>(std::lround(height / dp)));
  for (std::size_t k = 0; k < out.profile.size(); ++k) out.profile[k].depth_over_dp = k + 0.5;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    const double yi = y0.at(ps.id()[i]);
    const double d = height - yi;
    {
      const double sv = rho * g * d;
      const double eh = std::abs(s[6 * i] + K0 * sv) / (K0 * sv);
      const double ev = std::abs(s[6 * i + 1] + sv) / sv;
      auto& layer = out.profile.at(static_cast<std::size_t>(std::lround(d / dp - 0.5)));
      const bool at_wall = x[2 * i] < dp || x[2 * i] > width - dp;
      double& h = at_wall ? layer.horizontal_wall : layer.horizontal_centre;
      double& v = at_wall ? layer.vertical_wall : layer.vertical_centre;
      h = std::max(h, eh);
      v = std::max(v, ev);
    }
    if (d < dp) {
      settlement += yi - x[2 * i + 1];
      settlement_exact += rho * g * (height * yi - 0.5 * yi * yi) / M;
      ++n_top;
    }
    if (d < 3 * dp) continue;
    const double sv = rho * g * d;
    out.vertical_error = std::max(out.vertical_error, std::abs(s[6 * i + 1] + sv) / sv);
    out.horizontal_error = std::max(out.horizontal_error, std::abs(s[6 * i] + K0 * sv) / (K0 * sv));
    out.out_of_plane_error = std::max(
        out.out_of_plane_error, std::abs(s[6 * i + 2] - nu * (s[6 * i] + s[6 * i + 1])) / (K0 * sv));
  }
  // From the K0 state the column is already in equilibrium: the top moves by the discrete
  // misfit only, reported against the settlement of gravity loading from zero stress.
  out.settlement_error = std::abs(settlement) / settlement_exact;
  out.result = level_result(run, level, dp);
  out.result.error = std::max(out.vertical_error, out.horizontal_error);
  out.result.passed = out.result.error <= target;
  out.max_speed = run.summary.back()[5];
  out.dt = run.result.initial_dt;
  (void)n_top;
  return out;
}

K0LayersLevel run_k0_layers_level(const VerifyOptions& options, int level) {
  const double dp = 0.05 / std::pow(2.0, level);
  const std::string set_dp = setting("sph.dp", dp);
  const std::string scene_file = options.scenes_dir + "/k0-layers.prm";
  Scene initial(scene_file, {set_dp});
  const std::map<std::int32_t, double> y0 = initial_heights(initial);
  K0LayersLevel out;
  // The closed form from the scene's keys, apart from the module's overburden sum.
  auto measure = [&](const core::Parameters& prm, const sph::ParticleSet& ps, bool at_start) {
    const double g = prm.real("sph.gravity");
    const auto names = prm.list("sph.soil.materials");
    double rho[2], k0[2];
    for (int k = 0; k < 2; ++k) {
      const std::string sec = "sph.soil." + names.at(k);
      rho[k] = prm.real(sec + ".density");
      const double nu = prm.real(sec + ".poisson_ratio");
      k0[k] = nu / (1 - nu);
    }
    const double* s = ps.data(sph::Field::stress);
    for (std::size_t i = 0; i < ps.n_active(); ++i) {
      if (ps.kind()[i] != sph::Kind::fluid) continue;
      const double d = height - y0.at(ps.id()[i]);
      const int layer = ps.material()[i];
      const double sv = g * (rho[0] * std::min(d, cover_height) +
                             rho[1] * std::max(d - cover_height, 0.0));
      const double ev = std::abs(s[6 * i + 1] + sv) / sv;
      const double eh = std::abs(s[6 * i] + k0[layer] * sv) / (k0[layer] * sv);
      if (at_start) {
        out.initial_error = std::max({out.initial_error, ev, eh});
        continue;
      }
      if (d < 3 * dp) continue;
      if (std::abs(d - cover_height) < 2 * dp) {
        out.interface_vertical_error = std::max(out.interface_vertical_error, ev);
        out.interface_horizontal_error = std::max(out.interface_horizontal_error, eh);
      } else {
        out.vertical_error[layer] = std::max(out.vertical_error[layer], ev);
        out.horizontal_error[layer] = std::max(out.horizontal_error[layer], eh);
      }
    }
  };
  // The state as the module built it, seen at t = 0 of the run.
  const CaseRun run = run_case(
      options, scene_file, {set_dp}, "k0-layers-level" + std::to_string(level), {0.0},
      [&](double, const sph::ParticleSet& ps) { measure(initial.parameters(), ps, true); });
  measure(run.scene->parameters(), run.scene->sph_stage()->particles(), false);
  out.result = level_result(run, level, dp);
  out.result.error = std::max({out.vertical_error[0], out.vertical_error[1],
                               out.horizontal_error[0], out.horizontal_error[1]});
  out.result.passed = out.result.error <= layers_target;
  out.max_speed = run.summary.back()[5];
  return out;
}

int verify_k0_layers(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  bool passed = false;
  for (int k = 0; k < options.levels; ++k) {
    const K0LayersLevel l = run_k0_layers_level(options, k);
    passed = l.result.passed;
    rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                    l.result.wall_seconds, l.result.error, l.vertical_error[0],
                    l.horizontal_error[0], l.vertical_error[1], l.horizontal_error[1],
                    l.interface_vertical_error, l.interface_horizontal_error, l.initial_error,
                    l.max_speed, passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  k0-layers level " << k << ": dp = " << l.result.dp << " m, " << l.result.particles
      << " particles, " << l.result.steps << " steps, " << l.result.wall_seconds
      << " s, cover sigma_v / sigma_h error " << 100 * l.vertical_error[0] << " / "
      << 100 * l.horizontal_error[0] << " %, fill " << 100 * l.vertical_error[1] << " / "
      << 100 * l.horizontal_error[1] << " %, interface band " << 100 * l.interface_vertical_error
      << " / " << 100 * l.interface_horizontal_error << " %";
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/k0-layers.csv",
              {"level", "dp [m]", "particles", "steps", "wall [s]",
               "error (max in-layer stress error)", "cover sigma_v error", "cover sigma_h error",
               "fill sigma_v error", "fill sigma_h error", "interface band sigma_v error",
               "interface band sigma_h error", "initial state error", "max speed at end [m/s]",
               "passed"},
              rows);
  return passed ? 0 : 1;
}

int verify_k0_column(const VerifyOptions& options) {
  std::vector<LevelResult> levels;
  std::vector<std::vector<double>> rows, profile_rows;
  for (int k = 0; k < options.levels; ++k) {
    const K0Level l = run_k0_level(options, k);
    levels.push_back(l.result);
    for (const auto& p : l.profile)
      profile_rows.push_back({double(k), l.result.dp, p.depth_over_dp, p.horizontal_wall,
                              p.horizontal_centre, p.vertical_wall, p.vertical_centre});
    rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                    l.result.wall_seconds, l.result.error, l.vertical_error, l.horizontal_error,
                    l.out_of_plane_error, l.settlement_error, l.max_speed, l.dt,
                    l.result.passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  k0-column level " << k << ": dp = " << l.result.dp << " m, " << l.result.particles
      << " particles, " << l.result.steps << " steps (dt " << l.dt << " s), "
      << l.result.wall_seconds << " s, sigma_v error " << 100 * l.vertical_error
      << " %, sigma_h error " << 100 * l.horizontal_error << " %, sigma_zz error "
      << 100 * l.out_of_plane_error << " %, settlement error " << 100 * l.settlement_error
      << " %, max speed " << l.max_speed << " m/s";
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/k0-column.csv",
              {"level", "dp [m]", "particles", "steps", "wall [s]",
               "error (max stress error, d > 3 dp)", "sigma_v error", "sigma_h error",
               "sigma_zz error", "settlement error", "max speed at end [m/s]", "dt [s]", "passed"},
              rows);
  write_table(options.output_dir + "/k0-column-profile.csv",
              {"level", "dp [m]", "depth / dp", "sigma_h error at the walls",
               "sigma_h error between", "sigma_v error at the walls", "sigma_v error between"},
              profile_rows);
  return levels.back().passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
