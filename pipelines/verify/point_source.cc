#include "pipelines/verify/point_source.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/log.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "sph/transport.h"

namespace geohazard::pipelines {

namespace {
/// Target of the issue: below 2 % away from the source.
constexpr double target = 0.02;
/// The compared region: from 2 cm past the source to x = 0.2 m (5 cm before the outflow face).
constexpr double near = 0.02, far = 0.2;
}  // namespace

double wilson_miller(double x, double y, double M, double n, double v, double DL, double DT) {
  const double r = std::sqrt(x * x + y * y * DL / DT);
  const double z = v * r / (2 * DL);
  // exp(v x / (2 D_L)) K0(z) = exp(v x / (2 D_L) - z) (e^z K0(z)); e^z K0(z) from its
  // asymptotic series above z = 50, where K0 alone underflows.
  double scaled;
  if (z < 50) {
    scaled = std::exp(v * x / (2 * DL)) * std::cyl_bessel_k(0.0, z);
  } else {
    const double u = 1 / (8 * z);
    const double series = 1 - u * (1 - 4.5 * u * (1 - 25.0 / 6 * u));  // 1 - 1/8z + 9/128z^2 - ...
    scaled = std::exp(v * x / (2 * DL) - z) * std::sqrt(M_PI / (2 * z)) * series;
  }
  return M / (2 * M_PI * n * std::sqrt(DL * DT)) * scaled;
}

PointSourceLevel run_point_source_level(const VerifyOptions& options, int level) {
  const double dp = 0.005 / std::pow(2.0, level);
  const std::string scene_file = options.scenes_dir + "/point-source.prm";
  // The source on the particle nearest the origin (the lattice starts at the tank's corner).
  const Scene probe(scene_file, {setting("sph.dp", dp)});
  const auto& p = probe.parameters();
  const auto tank = p.tuples("geometry.tank")[0];
  const auto source = p.tuples("sph.transport.sources")[0];
  const double xs = tank[0] + (std::floor((0 - tank[0]) / dp) + 0.5) * dp;
  const double ys = tank[1] + (std::floor((0 - tank[1]) / dp) + 0.5) * dp;
  std::ostringstream src;
  src.precision(17);
  src << "sph.transport.sources=" << xs << ", " << ys << ", " << source[2];
  const double end = p.real("sph.end_time");
  std::vector<double> before;
  auto region = [&](double x) { return x - xs >= near && x <= far; };
  const CaseRun run = run_case(options, scene_file, {setting("sph.dp", dp), src.str()},
                               "point-source-level" + std::to_string(level), {0.9 * end},
                               [&](double, const sph::ParticleSet& ps) {
                                 const double* c = ps.data(sph::Field::concentration);
                                 before.assign(c, c + ps.size());
                               });
  const sph::SphStage& stage = *run.scene->sph_stage();
  const auto& prm = run.scene->parameters();
  const auto& transport = dynamic_cast<const sph::TransportModule&>(stage.module(0));
  const double n = transport.porosity();
  const double v = prm.tuples("sph.transport.darcy_flux")[0][0] / n;
  const double DL = prm.real("sph.transport.longitudinal_dispersivity") * v +
                    prm.real("sph.transport.molecular_diffusion");
  const double DT = prm.real("sph.transport.transverse_dispersivity") * v +
                    prm.real("sph.transport.molecular_diffusion");
  const double M = source[2];
  // The impermeable walls at y0 and y1 reflect the source: its images at ys + 2 k H and
  // 2 y0 - ys + 2 k H (H = y1 - y0); five pairs on each side are far more than enough.
  const double y0 = tank[1], H = tank[3] - tank[1];
  auto exact = [&](double x, double y) {
    double sum = 0;
    for (int k = -5; k <= 5; ++k)
      sum += wilson_miller(x - xs, y - (ys + 2 * k * H), M, n, v, DL, DT) +
             wilson_miller(x - xs, y - (2 * y0 - ys + 2 * k * H), M, n, v, DL, DT);
    return sum;
  };
  const auto& ps = stage.particles();
  const double* x = ps.data(sph::Field::position);
  const double* c = ps.data(sph::Field::concentration);
  PointSourceLevel out;
  out.result = level_result(run, level, dp);
  double e2 = 0, x2 = 0, cmax = 0, change = 0;
  out.c_min = 1e300;
  std::vector<std::pair<double, std::size_t>> row;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    out.c_min = std::min(out.c_min, c[i]);
    if (!region(x[2 * i])) continue;
    const double ce = exact(x[2 * i], x[2 * i + 1]);
    e2 += (c[i] - ce) * (c[i] - ce);
    x2 += ce * ce;
    cmax = std::max(cmax, ce);
    if (i < before.size()) change = std::max(change, std::abs(c[i] - before[i]));
    if (std::abs(x[2 * i + 1] - ys) < 0.25 * dp) row.emplace_back(x[2 * i], i);
  }
  std::sort(row.begin(), row.end());
  for (const auto& [xi, i] : row) {
    const double ce = exact(xi, x[2 * i + 1]);
    out.x.push_back(xi);
    out.c.push_back(c[i]);
    out.exact.push_back(ce);
    out.centre_error = std::max(out.centre_error, std::abs(c[i] - ce) / ce);
  }
  out.l2_error = std::sqrt(e2 / x2);
  out.steady_change = change / cmax;
  const auto& b = transport.balance();
  out.balance_error =
      std::abs(transport.solute(ps) - transport.initial_solute() - (b.in - b.out - b.decayed)) /
      b.in;
  out.result.error = out.l2_error;
  out.result.passed = out.l2_error <= target;
  return out;
}

int verify_point_source(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows, profile;
  std::vector<LevelResult> levels;
  for (int k = 0; k < options.levels; ++k) {
    const PointSourceLevel l = run_point_source_level(options, k);
    levels.push_back(l.result);
    rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                    l.result.wall_seconds, l.l2_error, l.centre_error, l.c_min, l.steady_change,
                    l.balance_error, l.result.passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  point-source level " << k << ": dp = " << l.result.dp << " m, " << l.result.particles
      << " particles, " << l.result.steps << " steps, " << l.result.wall_seconds << " s, L2 error "
      << 100 * l.l2_error << " %, on the source's row within " << 100 * l.centre_error
      << " %, c min " << l.c_min << ", change over the last tenth " << 100 * l.steady_change
      << " %";
    core::Log::info(m.str());
    if (k + 1 == options.levels)
      for (std::size_t i = 0; i < l.x.size(); ++i) profile.push_back({l.x[i], l.c[i], l.exact[i]});
  }
  const auto orders = convergence_orders(levels);
  for (std::size_t k = 0; k < rows.size(); ++k)
    rows[k].insert(rows[k].end() - 1, k == 0 ? std::nan("") : orders[k - 1]);
  write_table(
      options.output_dir + "/point-source.csv",
      {"level", "dp [m]", "particles", "steps", "wall [s]",
       "error (L2 of c - c_exact, relative, 2 cm past the source to x = 0.2 m)",
       "max |c - c_exact| / c_exact on the source's row", "c min",
       "change over the last tenth / max c", "solute balance error", "observed order", "passed"},
      rows);
  write_table(options.output_dir + "/point-source-profile.csv",
              {"x [m]", "c / c0 on the source's row", "c / c0 exact"}, profile);
  return levels.back().passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
