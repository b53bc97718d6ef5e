// Griffiths & Lane (1999), Example 1: factor of safety of a homogeneous 2:1 slope by strength
// reduction, at several mesh sizes (verification_cases.md).
#include <cmath>
#include <sstream>

#include "core/log.h"
#include "fem_init/fem_stage.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "pipelines/verify/slope_stability.h"

namespace geohazard::pipelines {

namespace {
constexpr double published = 1.4;  ///< Griffiths & Lane (1999); Bishop & Morgenstern: 1.38
constexpr double target = 0.03;    ///< |FoS - 1.4| on the finest mesh (the issue's figure)
}  // namespace

SlopeLevel run_fem_slope_level(const VerifyOptions& options, int level) {
  SlopeLevel l;
  l.level = level;
  l.element_size = 2.0 / std::pow(std::sqrt(2.0), level);
  const nlohmann::ordered_json r =
      run_fem_case(options, "griffiths-lane-slope.prm",
                   {"fem.refinements=0", "fem.mesh_size_factor=" + std::to_string(l.element_size)},
                   "fem-slope-level" + std::to_string(level))
          .record;
  const auto& f = r["strength reduction"];
  l.cells = r["cells"].get<std::size_t>();
  l.dofs = r["displacement dofs"].get<std::size_t>();
  l.wall_seconds = r["wall time solve [s]"].get<double>() + f["wall time [s]"].get<double>();
  l.fos = f["factor of safety"].get<double>();
  l.stable_factor = f["stable factor"].get<double>();
  l.failed_factor = f["failed factor"].get<double>();
  l.bracketed = f["bracketed"].get<bool>();
  l.error = std::abs(l.fos - published);
  return l;
}

int verify_fem_slope(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  bool passed = false;
  for (int k = 0; k < options.levels; ++k) {
    const SlopeLevel l = run_fem_slope_level(options, k);
    passed = l.bracketed && l.error <= target;
    rows.push_back({double(k), l.element_size, double(l.cells), double(l.dofs), l.wall_seconds,
                    l.fos, l.stable_factor, l.failed_factor, l.error, passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  fem-slope level " << k << ": element size " << l.element_size << " m, " << l.cells
      << " cells, FoS " << l.fos << " (stable " << l.stable_factor << ", fails "
      << l.failed_factor << "), |FoS - 1.4| = " << l.error << ", " << l.wall_seconds << " s";
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/fem-slope.csv",
              {"level", "element size [m]", "cells", "dofs", "wall [s]", "FoS", "stable F",
               "failed F", "error |FoS - 1.4|", "passed"},
              rows);
  return passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
