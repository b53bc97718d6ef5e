// Steady seepage through a rectangular dam in the two-phase SPH soil: Charny's discharge and
// the FEM stage's phreatic surface (verification_cases.md; issue: two-phase soil).
#include "pipelines/verify/charny_sph.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/log.h"
#include "fem_init/fem_stage.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "sph/sph_stage.h"

namespace geohazard::pipelines {

namespace {
/// The targets: the discharge within 2 % of Charny's, and here the phreatic surface
/// within 2 % of h1 of the FEM stage's.
constexpr double target = 0.02;
/// The run is taken as steady when the inflow and the outflow differ by less than this share
/// of q (the storage's rate of change).
constexpr double steady_target = 1e-2;
/// The dam (charny_dam_short.geo): length, reservoir and tailwater levels [m].
constexpr double L = 10, h1 = 10, h2 = 2;

std::string material(double anisotropy) {
  std::ostringstream m;
  m.precision(17);
  m << "fem.materials=dam: rho = 2000, E = 3e7, nu = 0.3, k_h = 1e-4, k_v = " << 1e-4 * anisotropy
    << ", g_a = 20, g_n = 3, g_l = 0.5, k_rel_min = 1e-6";
  return m.str();
}

std::string variant(double anisotropy) {
  if (anisotropy == 1.0) return "";
  std::ostringstream m;
  m << "-kv" << anisotropy;
  return m.str();
}

/// The height where u crosses 0 going up each column of soil particles, by the column.
std::map<long, std::pair<double, double>> phreatic_surface(const sph::ParticleSet& ps, double dp) {
  const double* x = ps.data(sph::Field::position);
  const double* u = ps.data(sph::Field::pore_pressure);
  std::map<long, std::vector<std::pair<double, double>>> columns;  // y, u by column
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    columns[std::lround(x[2 * i] / dp - 0.5)].push_back({x[2 * i + 1], u[i]});
  }
  std::map<long, std::pair<double, double>> surface;  // column -> (x, y)
  for (auto& [c, points] : columns) {
    std::sort(points.begin(), points.end());
    for (std::size_t k = 0; k + 1 < points.size(); ++k) {
      const auto [ya, ua] = points[k];
      const auto [yb, ub] = points[k + 1];
      if (ua >= 0 && ub < 0) {
        surface[c] = {(c + 0.5) * dp, ya + (yb - ya) * ua / (ua - ub)};
        break;
      }
    }
  }
  return surface;
}
}  // namespace

std::array<double, 2> phreatic_difference(const std::vector<std::array<double, 2>>& surface,
                                          const std::vector<std::array<double, 2>>& line) {
  std::vector<double> x, y;
  for (const auto& p : line) {
    x.push_back(p[0]);
    y.push_back(p[1]);
  }
  double largest = 0, square = 0;
  int points = 0;
  for (const auto& p : surface) {
    const double at = interpolate(x, y, p[0]);
    if (std::isnan(at)) continue;
    const double d = std::abs(p[1] - at) / h1;
    largest = std::max(largest, d);
    square += d * d;
    ++points;
  }
  return {largest, points > 0 ? std::sqrt(square / points) : 0.0};
}

CharnyFem charny_fem(const VerifyOptions& options, double anisotropy) {
  const FemCaseRun run =
      run_fem_case(options, "charny-dam.prm",
                   {"fem.refinements=2", "fem.mesh=../../meshes/verification/charny_dam_short.geo",
                    material(anisotropy)},
                   "charny-sph-fem" + variant(anisotropy));
  CharnyFem fem;
  const auto& s = run.record["seepage"];
  fem.exit_height = s["seepage face exit height [m]"].get<double>();
  fem.face_share =
      -s["inflow face [m^2/s]"].get<double>() / s["inflow upstream [m^2/s]"].get<double>();
  // Points of the same x (a vertical and a horizontal edge) averaged.
  std::map<double, std::pair<double, int>> by_x;
  for (const auto& p : read_phreatic_line(run.output_dir)) {
    auto& sum = by_x[p[0]];
    sum.first += p[1];
    sum.second += 1;
  }
  for (const auto& [x, p] : by_x) fem.line.push_back({x, p.first / p.second});
  return fem;
}

CharnySphLevel run_charny_sph_level(const VerifyOptions& options, int level, double anisotropy,
                                    const CharnyFem& fem) {
  const std::string scene_file = options.scenes_dir + "/charny-dam-sph.prm";
  const double dp = 0.5 / std::pow(2.0, level);
  double k_h = 0;
  {
    Scene s(scene_file, {setting("sph.dp", dp)});
    k_h = s.parameters().real("sph.soil.hydraulic_conductivity");
  }
  std::vector<std::string> overrides = {setting("sph.dp", dp)};
  if (anisotropy != 1.0)
    overrides.push_back(setting("sph.soil.vertical_hydraulic_conductivity", anisotropy * k_h));
  const CaseRun run =
      run_case(options, scene_file, overrides,
               "charny-sph" + variant(anisotropy) + "-level" + std::to_string(level));
  CharnySphLevel out;
  out.q_charny = k_h * (h1 * h1 - h2 * h2) / (2 * L);
  const nlohmann::json report = run.scene->sph_stage()->module(0).report();
  const auto& walls = report.at("drained_walls (water out < 0: in)");
  out.q_in = -walls.at(0).at("discharge at the end [m2/s]").get<double>();
  const double q_toe = walls.at(1).at("discharge at the end [m2/s]").get<double>();
  const double q_face = report.at("discharge through the drained surface at the end [m2/s]");
  out.imbalance = std::abs(out.q_in - q_toe - q_face) / out.q_charny;
  out.face_share = q_face / (q_toe + q_face);
  out.flow_substeps = report.value("flow sub-steps per step, mean", 0.0);
  const auto surface = phreatic_surface(run.scene->sph_stage()->particles(0), dp);
  for (const auto& [c, p] : surface) out.surface.push_back({p.first, p.second});
  const auto difference = phreatic_difference(out.surface, fem.line);
  out.line_difference = difference[0];
  out.line_rms = difference[1];
  const long last = std::lround(L / dp) - 1;  // the column next to the downstream face
  out.exit_height = surface.count(last) ? surface.at(last).second : h2;
  out.fem_exit_height = fem.exit_height;
  out.fem_face_share = fem.face_share;
  out.result = level_result(run, level, dp);
  out.result.error = std::abs(out.q_in / out.q_charny - 1);
  out.result.passed = out.result.error <= target && out.line_difference <= target &&
                      out.imbalance <= steady_target && !surface.empty();
  return out;
}

int verify_charny_sph(const VerifyOptions& options) {
  bool passed = true;
  for (const double anisotropy : {1.0, 0.25}) {
    const CharnyFem fem = charny_fem(options, anisotropy);
    std::vector<std::vector<double>> rows;
    for (int k = 0; k < options.levels; ++k) {
      const CharnySphLevel l = run_charny_sph_level(options, k, anisotropy, fem);
      if (k == options.levels - 1) passed = passed && l.result.passed;
      rows.push_back({anisotropy, double(k), l.result.dp, double(l.result.particles),
                      double(l.result.steps), l.result.wall_seconds, l.q_in, l.q_charny,
                      l.result.error, l.imbalance, l.face_share, l.fem_face_share, l.exit_height,
                      l.fem_exit_height, l.line_difference, l.line_rms, l.flow_substeps,
                      l.result.passed ? 1.0 : 0.0});
      std::ostringstream m;
      m << "  charny-sph k_v/k_h = " << anisotropy << " level " << k << ": dp = " << l.result.dp
        << " m, " << l.result.particles << " particles, " << l.result.steps << " steps ("
        << l.flow_substeps << " flow sub-steps each), " << l.result.wall_seconds << " s; q "
        << l.q_in << " m2/s (Charny " << l.q_charny << "), error " << 100 * l.result.error
        << " %, in - out " << 100 * l.imbalance << " % of q; seepage face " << 100 * l.face_share
        << " % of q (FEM " << 100 * l.fem_face_share << " %), exit at y = " << l.exit_height
        << " m (FEM " << l.fem_exit_height << " m); phreatic surface within "
        << 100 * l.line_difference << " % of h1 of the FEM's (" << 100 * l.line_rms << " % rms)";
      core::Log::info(m.str());
    }
    write_table(
        options.output_dir + "/charny-sph" + variant(anisotropy) + ".csv",
        {"k_v/k_h", "level", "dp [m]", "particles", "steps", "wall [s]", "q in [m2/s]",
         "q Charny [m2/s]", "error |q/q_C - 1|", "|q_in - q_out|/q_C", "face share of q",
         "FEM face share", "exit height [m]", "FEM exit height [m]", "phreatic max|y - y_FEM|/h1",
         "phreatic rms(y - y_FEM)/h1", "flow sub-steps per step", "passed"},
        rows);
  }
  return passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
