#include "pipelines/verify/geostatic.h"

#include <cmath>
#include <limits>
#include <sstream>

#include "core/log.h"
#include "fem_init/fem_stage.h"
#include "fem_init/settings.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"

namespace geohazard::pipelines {

namespace {
/// The exact stress is linear and the degree-2 displacement holds it: only round-off and the
/// CG tolerance (1e-12) remain, so the issue asks for 1e-8 relative.
constexpr double target = 1e-8;
/// Height of the column of meshes/verification/k0_column.geo [m].
constexpr double column_height = 10.0;

struct ColumnRun {
  nlohmann::ordered_json record;
  double error = 0;
  std::vector<double> stresses;          ///< FemStage::quadrature_stresses()
  double gravity = 0;                    ///< fem.gravity of the scene [m/s^2]
  fem_init::MaterialProperties material;  ///< the column's (its only) material
};

ColumnRun run_column(const VerifyOptions& options, int level, const std::string& method) {
  const FemCaseRun run = run_fem_case(
      options, "fem-k0-column.prm",
      {"fem.refinements=" + std::to_string(level), "fem.geostatic.method=" + method},
      "fem-k0-column-" + method + "-level" + std::to_string(level));
  Scene& scene = *run.scene;
  ColumnRun out;
  out.record = run.record;
  // The physical constants are the scene's; the height is the mesh's.
  const fem_init::FemSettings settings = fem_init::read_settings(scene.parameters());
  out.gravity = settings.gravity;
  out.material = settings.materials.at(0);
  const double g = out.gravity, H = column_height, rho = out.material.rho;
  const double nu = out.material.nu;
  const double K0 = nu / (1 - nu);
  const double scale = rho * g * H;
  out.stresses = scene.fem_stage()->quadrature_stresses();
  const std::vector<double>& q = out.stresses;
  for (std::size_t i = 0; i + 6 < q.size() + 1; i += 7) {
    const double sv = -rho * g * (H - q[i + 1]);
    const double exact[4] = {K0 * sv, sv, K0 * sv, 0.0};
    for (int k = 0; k < 4; ++k)
      out.error = std::max(out.error, std::abs(q[i + 2 + k] - exact[k]) / scale);
  }
  return out;
}
}  // namespace

K0ColumnLevel run_k0_column_level(const VerifyOptions& options, int level) {
  K0ColumnLevel l;
  l.level = level;
  const ColumnRun gravity = run_column(options, level, "gravity");
  const ColumnRun k0 = run_column(options, level, "k0");
  l.cells = gravity.record["cells"].get<std::size_t>();
  l.dofs = gravity.record["displacement dofs"].get<std::size_t>();
  l.wall_seconds = gravity.record["wall time solve [s]"].get<double>();
  l.gravity_error = gravity.error;
  l.k0_error = k0.error;
  // The K0 procedure (stress from the overburden) against gravity loading (a finite-element
  // solve) at the same points: two computations that share no code but the mesh.
  const double scale = gravity.material.rho * gravity.gravity * column_height;
  if (gravity.stresses.size() != k0.stresses.size())
    l.k0_vs_gravity = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 6 < gravity.stresses.size() + 1; i += 7) {
    if (k0.stresses[i] != gravity.stresses[i] || k0.stresses[i + 1] != gravity.stresses[i + 1])
      l.k0_vs_gravity = std::numeric_limits<double>::infinity();  // not the same points
    for (int k = 2; k < 6; ++k)
      l.k0_vs_gravity = std::max(
          l.k0_vs_gravity, std::abs(k0.stresses[i + k] - gravity.stresses[i + k]) / scale);
  }
  const double H = column_height, rho = gravity.material.rho, E = gravity.material.E;
  const double nu = gravity.material.nu, g = gravity.gravity;
  const double M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));
  const double settlement = rho * g * H * H / (2 * M);
  l.settlement_error =
      std::abs(gravity.record["max nodal displacement [m]"].get<double>() - settlement) / settlement;
  l.passed = l.gravity_error <= target && l.k0_error <= target && l.k0_vs_gravity <= target &&
             l.settlement_error <= target;
  return l;
}

int verify_fem_k0_column(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  bool passed = true;
  for (int k = 0; k < options.levels; ++k) {
    const K0ColumnLevel l = run_k0_column_level(options, k);
    rows.push_back({double(k), double(l.cells), double(l.dofs), l.wall_seconds, l.gravity_error,
                    l.k0_error, l.k0_vs_gravity, l.settlement_error, l.passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  fem-k0-column level " << k << ": " << l.cells << " cells, " << l.dofs << " dofs, "
      << l.wall_seconds << " s, stress error gravity " << l.gravity_error << ", K0 procedure "
      << l.k0_error << ", K0 against gravity loading " << l.k0_vs_gravity << ", settlement "
      << l.settlement_error;
    core::Log::info(m.str());
    passed = passed && l.passed;
  }
  write_table(options.output_dir + "/fem-k0-column.csv",
              {"level", "cells", "dofs", "wall [s]",
               "error (max |sigma - exact|/(rho g H), gravity loading)",
               "error K0 procedure", "K0 procedure against gravity loading",
               "settlement error", "passed"},
              rows);
  return passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
