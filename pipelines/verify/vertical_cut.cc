#include "pipelines/verify/vertical_cut.h"

#include <array>
#include <cmath>
#include <map>
#include <sstream>

#include "core/log.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"

namespace geohazard::pipelines {

namespace {
constexpr double stability_number = 3.83;  ///< H_c gamma / c_u (verification_cases.md)
constexpr double height = 1.0;             ///< cut height H of vertical-cut.prm [m]

CutRun run_cut(const VerifyOptions& options, int level, double ratio,
               const std::vector<std::string>& overrides) {
  const double dp = 0.04 / std::pow(2.0, level);
  const std::string scene_file = options.scenes_dir + "/vertical-cut.prm";
  std::vector<std::string> all = {setting("sph.dp", dp)};
  all.insert(all.end(), overrides.begin(), overrides.end());
  CutRun out;
  out.ratio = ratio;
  // gamma from the scene as given (density and gravity may be overridden).
  std::map<std::int32_t, std::array<double, 2>> x0;
  std::int32_t crest = -1;
  {
    Scene initial(scene_file, all);
    const auto& prm = initial.parameters();
    const double gamma = prm.real("sph.soil.density") * prm.real("sph.gravity");
    out.cohesion = gamma * height / (stability_number * ratio);
    const auto& ps = initial.sph_stage()->particles();
    const double* x = ps.data(sph::Field::position);
    double best = -1e300;
    for (std::size_t i = 0; i < ps.size(); ++i) {
      if (ps.kind()[i] != sph::Kind::fluid) continue;
      x0[ps.id()[i]] = {x[2 * i], x[2 * i + 1]};
      // The crest: the particle nearest the top of the face.
      if (x[2 * i] + x[2 * i + 1] > best) best = x[2 * i] + x[2 * i + 1], crest = ps.id()[i];
    }
  }
  all.push_back(setting("sph.soil.cohesion", out.cohesion));
  std::ostringstream name;
  name << "vertical-cut-level" << level << "-r" << std::lround(100 * ratio);
  const CaseRun run = run_case(options, scene_file, all, name.str());
  const auto& ps = run.scene->sph_stage()->particles();
  const double* x = ps.data(sph::Field::position);
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    const auto& p0 = x0.at(ps.id()[i]);
    const double u = std::hypot(x[2 * i] - p0[0], x[2 * i + 1] - p0[1]) / height;
    out.max_displacement = std::max(out.max_displacement, u);
    if (ps.id()[i] == crest) out.crest_displacement = u;
  }
  for (const auto& row : run.summary) out.peak_ke = std::max(out.peak_ke, row[3]);
  out.final_ke = run.summary.back()[3];
  out.stands = out.crest_displacement < cut_stands_below;
  out.steps = run.result.steps;
  out.wall_seconds = run.result.wall_seconds;
  out.particles = run.result.n_fluid + run.result.n_wall;
  return out;
}
}  // namespace

VerticalCutLevel run_vertical_cut_level(const VerifyOptions& options, int level,
                                        const std::vector<std::string>& overrides) {
  VerticalCutLevel out;
  out.low = run_cut(options, level, 0.8, overrides);
  out.high = run_cut(options, level, 1.2, overrides);
  out.result.level = level;
  out.result.dp = 0.04 / std::pow(2.0, level);
  out.result.particles = out.low.particles;
  out.result.steps = out.low.steps + out.high.steps;
  out.result.wall_seconds = out.low.wall_seconds + out.high.wall_seconds;
  out.result.error = out.low.crest_displacement;
  out.result.passed = out.low.stands && out.high.crest_displacement > cut_fails_above;
  return out;
}

int verify_vertical_cut(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  bool passed = false;
  for (int k = 0; k < options.levels; ++k) {
    const VerticalCutLevel l = run_vertical_cut_level(options, k);
    rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                    l.result.wall_seconds, l.result.error, l.low.cohesion, l.low.crest_displacement,
                    l.low.max_displacement, l.low.final_ke, l.high.cohesion,
                    l.high.crest_displacement, l.high.max_displacement, l.high.final_ke,
                    l.result.passed ? 1.0 : 0.0});
    passed = l.result.passed;
    std::ostringstream m;
    m << "  vertical-cut level " << k << ": dp = " << l.result.dp << " m, " << l.result.particles
      << " particles, " << l.result.wall_seconds << " s; 0.8 H_c (c_u " << l.low.cohesion
      << " Pa): crest moved " << 100 * l.low.crest_displacement << " % of H ("
      << (l.low.stands ? "stands" : "FAILS") << "); 1.2 H_c (c_u " << l.high.cohesion
      << " Pa): crest moved " << 100 * l.high.crest_displacement << " % of H ("
      << (l.high.crest_displacement > cut_fails_above ? "fails" : "DOES NOT FAIL") << ")";
    core::Log::info(m.str());
  }
  write_table(
      options.output_dir + "/vertical-cut.csv",
      {"level", "dp [m]", "particles", "steps", "wall [s]",
       "error (crest displacement / H at 0.8 H_c)", "c_u at 0.8 H_c [Pa]",
       "crest displacement / H at 0.8 H_c", "max displacement / H at 0.8 H_c",
       "final KE at 0.8 H_c [J/m]", "c_u at 1.2 H_c [Pa]", "crest displacement / H at 1.2 H_c",
       "max displacement / H at 1.2 H_c", "final KE at 1.2 H_c [J/m]", "passed"},
      rows);
  return passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
