// Steady seepage verification cases of the FEM stage (verification_cases.md): the rectangular
// dam (Charny), the dam with a toe drain (Kozeny) and the unsaturated column at steady
// infiltration (Gardner), each at several mesh levels (fem.refinements).
#include <cmath>
#include <fstream>
#include <sstream>

#include "core/log.h"
#include "fem_init/fem_stage.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "pipelines/verify/rainfall_column.h"
#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

namespace {

/// One FEM run of a seepage scene into runs/<name>-level<k>, with the nodal heads.
struct SeepageRun {
  nlohmann::ordered_json record;
  std::vector<double> heads;  ///< x, y, h per node
  std::string dir;
};

SeepageRun run_seepage(const VerifyOptions& options, const std::string& scene_file,
                       const std::vector<std::string>& overrides, const std::string& name,
                       int level) {
  const FemCaseRun run =
      run_fem_case(options, scene_file, overrides, name + "-level" + std::to_string(level));
  return {run.record, run.scene->fem_stage()->nodal_heads(), run.output_dir};
}

double seepage_seconds(const SeepageRun& r) {
  return r.record["seepage"]["wall time [s]"].get<double>();
}

}  // namespace

/// Charny (1951): q = K (h1^2 - h2^2) / (2 L) exactly, for any L, though the phreatic surface
/// lies above Dupuit's parabola and ends on a seepage face. Two dams: L = 50 m (the example of
/// verification_cases.md; L / h1 = 5, the face is shorter than the finest cells) and L = 10 m
/// (L / h1 = 1, a seepage face about 2 m high). Error: |q / q_Charny - 1|; target 1 % on the
/// finest level of both, with a wetted seepage face on the short dam.
int verify_fem_charny(const VerifyOptions& options) {
  constexpr double K = 1e-4, h1 = 10, h2 = 2, target = 0.01;
  std::vector<std::vector<double>> rows;
  bool passed = true;
  for (const double L : {50.0, 10.0}) {
    const std::string mesh = L == 50.0 ? "charny_dam.geo" : "charny_dam_short.geo";
    const double exact = K * (h1 * h1 - h2 * h2) / (2 * L);
    for (int k = 0; k < options.levels; ++k) {
      const SeepageRun r = run_seepage(
          options, "charny-dam.prm",
          {"fem.refinements=" + std::to_string(k), "fem.mesh=../../meshes/verification/" + mesh},
          L == 50.0 ? "fem-charny" : "fem-charny-short", k);
      const auto& s = r.record["seepage"];
      const double q = s["inflow upstream [m^2/s]"].get<double>();
      const double q_face = -s["inflow face [m^2/s]"].get<double>();
      const double error = std::abs(q / exact - 1);
      const double face = s["seepage face wetted length [m]"].get<double>();
      const double exit = s["seepage face exit height [m]"].get<double>();
      const bool ok = error <= target && (L == 50.0 || face > 0);
      if (k == options.levels - 1) passed = passed && ok;
      const double size = 0.5 / std::pow(2.0, k);
      rows.push_back({L, double(k), size, r.record["cells"].get<double>(),
                      s["head dofs"].get<double>(), seepage_seconds(r), q, exact, error,
                      q_face / q, face, face > 0 ? exit : h2, ok ? 1.0 : 0.0});
      std::ostringstream m;
      m << "  fem-charny L = " << L << " m level " << k << ": cell " << size << " m, q " << q
        << " m^2/s (Charny " << exact << "), error " << 100 * error << " %, seepage face "
        << face << " m wetted up to y = " << exit << " m carrying " << 100 * q_face / q
        << " % of q, " << seepage_seconds(r) << " s";
      core::Log::info(m.str());
    }
  }
  write_table(options.output_dir + "/fem-charny.csv",
              {"L [m]", "level", "cell size [m]", "cells", "dofs", "wall [s]", "q [m^2/s]",
               "q Charny [m^2/s]", "error |q/q_C - 1|", "face share of q", "wetted face [m]",
               "exit height [m]", "passed"},
              rows);
  return passed ? 0 : 1;
}

/// Kozeny (1931): H = 10 m at d = 40 m from the drain, k = 1e-6 m/s: q = k y0, phreatic line
/// y = sqrt(y0^2 + 2 y0 x). Errors: |q / (k y0) - 1| and max |y - y_Kozeny| / H over
/// 0 <= x <= d; target 2 % each on the finest level.
int verify_fem_kozeny(const VerifyOptions& options) {
  constexpr double k_s = 1e-6, H = 10, d = 40, target = 0.02;
  const double y0 = std::sqrt(d * d + H * H) - d;
  std::vector<std::vector<double>> rows;
  bool passed = false;
  for (int k = 0; k < options.levels; ++k) {
    const SeepageRun r = run_seepage(options, "kozeny-dam.prm",
                                     {"fem.refinements=" + std::to_string(k)}, "fem-kozeny", k);
    const auto& s = r.record["seepage"];
    const double q = s["inflow upstream [m^2/s]"].get<double>();
    const double q_error = std::abs(q / (k_s * y0) - 1);
    double line_error = 0;
    std::size_t n = 0;
    for (const auto& p : read_phreatic_line(r.dir))
      if (p[0] >= 0 && p[0] <= d) {
        line_error = std::max(line_error, std::abs(p[1] - std::sqrt(y0 * y0 + 2 * y0 * p[0])) / H);
        ++n;
      }
    passed = q_error <= target && line_error <= target && n > 0;
    const double size = 0.5 / std::pow(2.0, k);
    rows.push_back({double(k), size, r.record["cells"].get<double>(),
                    s["head dofs"].get<double>(), seepage_seconds(r), q, k_s * y0, q_error,
                    line_error, double(n), passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  fem-kozeny level " << k << ": cell " << size << " m, q " << q << " m^2/s (Kozeny "
      << k_s * y0 << "), error " << 100 * q_error << " %, phreatic line max error "
      << 100 * line_error << " % of H at " << n << " points, " << seepage_seconds(r) << " s";
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/fem-kozeny.csv",
              {"level", "cell size [m]", "cells", "dofs", "wall [s]", "q [m^2/s]",
               "q Kozeny [m^2/s]", "error |q/q_K - 1|", "line error max|dy|/H", "line points",
               "passed"},
              rows);
  return passed ? 0 : 1;
}

/// Steady infiltration r into a Gardner soil above a water table at z = 0:
/// psi(z) = ln[r/K_s + (1 - r/K_s) exp(-alpha z)] / alpha. Error: max |psi - psi_exact| over
/// the nodes / |psi(top)|; target 1 % on the finest level. Level k: 10 * 2^(k+1) cells high.
int verify_fem_gardner(const VerifyOptions& options) {
  constexpr double K_s = 1e-5, r_in = 1e-6, alpha = 1, top = 10, target = 0.01;
  auto exact = [&](double z) { return gardner_steady_head(z, r_in / K_s, alpha); };
  std::vector<std::vector<double>> rows;
  bool passed = false;
  for (int k = 0; k < options.levels; ++k) {
    const SeepageRun r = run_seepage(options, "gardner-column.prm",
                                     {"fem.refinements=" + std::to_string(k + 1)},
                                     "fem-gardner", k);
    double error = 0;
    for (std::size_t i = 0; i + 2 < r.heads.size(); i += 3) {
      const double z = r.heads[i + 1], psi = r.heads[i + 2] - z;
      error = std::max(error, std::abs(psi - exact(z)));
    }
    error /= std::abs(exact(top));
    const auto& s = r.record["seepage"];
    passed = error <= target;
    const double size = top / (10 * std::pow(2.0, k + 1));
    rows.push_back({double(k), size, r.record["cells"].get<double>(),
                    s["head dofs"].get<double>(), seepage_seconds(r), error,
                    s["iterations"].get<double>(), passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  fem-gardner level " << k << ": cell " << size << " m, max |psi error| / |psi_top| "
      << 100 * error << " %, " << s["iterations"].get<int>() << " iterations, "
      << seepage_seconds(r) << " s";
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/fem-gardner.csv",
              {"level", "cell height [m]", "cells", "dofs", "wall [s]", "error max|dpsi|/|psi_top|",
               "iterations", "passed"},
              rows);
  return passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
