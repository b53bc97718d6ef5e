#include "pipelines/verify/ogata_banks.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/log.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "sph/transport.h"

namespace geohazard::pipelines {

namespace {
/// Target of the issue: the L2 error below 1 % at the finest level.
constexpr double target = 0.01;
constexpr double end_time = 1e4;     ///< t of the comparison [s]
constexpr double sorption_R = 2;     ///< the sorption variant's R_d
constexpr double decay_rate = 1e-4;  ///< the decay variant's lambda [1/s]
const char* const variant_names[] = {"plain", "sorption", "decay", "darcy"};
}  // namespace

double erfcx(double z) {
  if (z < 10) return std::exp(z * z) * std::erfc(z);
  // The asymptotic series: its first omitted term is below 1e-7 of the sum from z = 10.
  const double u = 1 / (2 * z * z);
  return (1 - u * (1 - 3 * u * (1 - 5 * u * (1 - 7 * u)))) / (z * std::sqrt(M_PI));
}

double ogata_banks(double x, double t, double v, double D, double R, double lambda) {
  const double vr = v / R, Dr = D / R;
  const double u = vr * std::sqrt(1 + 4 * lambda * Dr / (vr * vr));
  const double s = 2 * std::sqrt(Dr * t);
  const double first = 0.5 * std::exp((vr - u) * x / (2 * Dr)) * std::erfc((x - u * t) / s);
  const double z = (x + u * t) / s;
  const double second = 0.5 * std::exp((vr + u) * x / (2 * Dr) - z * z) * erfcx(z);
  return first + second;
}

OgataBanksLevel run_ogata_banks_level(const VerifyOptions& options, int level,
                                      OgataBanksVariant variant, double dispersion) {
  const double dp = 0.01 / std::pow(2.0, level);
  const std::string name = variant_names[static_cast<int>(variant)];
  std::vector<std::string> overrides = {setting("sph.dp", dp)};
  if (dispersion > 0) overrides.push_back(setting("sph.transport.molecular_diffusion", dispersion));
  const std::string scene_file = options.scenes_dir + "/ogata-banks.prm";
  if (variant == OgataBanksVariant::sorption) {
    // K_d = (R_d - 1) n / rho_b with the scene's porosity and bulk density.
    const Scene scene(scene_file, overrides);
    const double prm_porosity = scene.parameters().real("sph.transport.porosity");
    const double prm_bulk_density = scene.parameters().real("sph.transport.bulk_density");
    overrides.push_back(setting("sph.transport.distribution_coefficient",
                                (sorption_R - 1) * prm_porosity / prm_bulk_density));
  }
  if (variant == OgataBanksVariant::decay)
    overrides.push_back(setting("sph.transport.decay_rate", decay_rate));
  if (variant == OgataBanksVariant::darcy) {
    // The scene's flux from the heads of its two faces: H = 1 m at the outflow face and
    // 1 m + q L / K at the inflow face.
    const Scene scene(scene_file, overrides);
    const auto& p = scene.parameters();
    const double q = p.tuples("sph.transport.darcy_flux")[0][0];
    const double L = p.tuples("geometry.tank")[0][2];
    const double K = p.real("sph.transport.hydraulic_conductivity");
    std::ostringstream heads;
    heads.precision(17);
    heads << "sph.transport.heads=-1, -1, 0.00001, 1: head " << 1 + q * L / K << "; " << L - 0.00001
          << ", -1, " << L + 1 << ", 1: head 1";
    overrides.push_back("sph.transport.flow=darcy");
    overrides.push_back("sph.transport.darcy_flux=0, 0");
    overrides.push_back(heads.str());
  }
  const CaseRun run =
      run_case(options, scene_file, overrides,
               "ogata-banks-" + name + "-level" + std::to_string(level) +
                   (dispersion > 0 ? "-D" + std::to_string(dispersion) : std::string()));
  const sph::SphStage& stage = *run.scene->sph_stage();
  const auto& prm = run.scene->parameters();
  const auto& transport = dynamic_cast<const sph::TransportModule&>(stage.module(0));
  const double n = transport.porosity();
  // The darcy variant's flux is the plain scene's.
  const Scene plain(scene_file, {setting("sph.dp", dp)});
  const double q_scene = plain.parameters().tuples("sph.transport.darcy_flux")[0][0];
  const double v = q_scene / n;
  const double D = prm.real("sph.transport.molecular_diffusion");
  const double R = transport.retardation(), lambda = prm.real("sph.transport.decay_rate");
  const double t = run.result.time;
  const auto& ps = stage.particles();
  const double* x = ps.data(sph::Field::position);
  const double* c = ps.data(sph::Field::concentration);
  const double height = prm.tuples("geometry.tank")[0][3];
  OgataBanksLevel out;
  out.variant = name;
  out.result = level_result(run, level, dp);
  double e2 = 0, x2 = 0;
  out.c_min = 1e300;
  out.c_max = -1e300;
  struct Point {
    double x, c, exact;
  };
  std::vector<Point> row;
  const double* q = ps.data(sph::Field::darcy_flux);
  const double* head = ps.has(sph::Field::head) ? ps.data(sph::Field::head) : nullptr;
  const double L = prm.tuples("geometry.tank")[0][2];
  const double K = prm.real("sph.transport.hydraulic_conductivity");
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    // Between the heads 1 + q L / K and 1 m the head falls linearly.
    if (head)
      out.head_error =
          std::max(out.head_error,
                   std::abs(head[i] - (1 + q_scene * (L - x[2 * i]) / K)) / (q_scene * L / K));
    out.flux_error =
        std::max(out.flux_error, std::hypot(q[2 * i] - q_scene, q[2 * i + 1]) / q_scene);
    const double exact = ogata_banks(x[2 * i], t, v, D, R, lambda);
    e2 += (c[i] - exact) * (c[i] - exact);
    x2 += exact * exact;
    out.max_error = std::max(out.max_error, std::abs(c[i] - exact));
    out.c_min = std::min(out.c_min, c[i]);
    out.c_max = std::max(out.c_max, c[i]);
    if (std::abs(x[2 * i + 1] - (std::floor(0.5 * height / dp) + 0.5) * dp) < 0.25 * dp)
      row.push_back({x[2 * i], c[i], exact});
  }
  std::sort(row.begin(), row.end(), [](const Point& a, const Point& b) { return a.x < b.x; });
  for (const auto& p : row) {
    out.x.push_back(p.x);
    out.c.push_back(p.c);
    out.exact.push_back(p.exact);
  }
  out.l2_error = std::sqrt(e2 / x2);
  const auto& b = transport.balance();
  out.balance_error =
      std::abs(transport.solute(ps) - transport.initial_solute() - (b.in - b.out - b.decayed)) /
      b.in;
  out.wall_exchange = std::abs(b.walls) / b.in;
  out.substeps = transport.most_substeps();
  out.result.error = out.l2_error;
  out.result.passed = out.l2_error <= target;
  return out;
}

std::vector<OgataBanksLevel> run_peclet_cases(const VerifyOptions& options) {
  const Scene scene(options.scenes_dir + "/ogata-banks.prm", {});
  const auto& prm = scene.parameters();
  const double v =
      prm.tuples("sph.transport.darcy_flux")[0][0] / prm.real("sph.transport.porosity");
  const int level = 2;
  const double dp = 0.01 / std::pow(2.0, level);
  std::vector<OgataBanksLevel> out;
  for (double peclet : {1.0, 10.0, 100.0})
    out.push_back(run_ogata_banks_level(options, level, OgataBanksVariant::plain, v * dp / peclet));
  return out;
}

int verify_ogata_banks(const VerifyOptions& options) {
  bool met = true;
  std::vector<std::vector<double>> profile;
  for (int variant = 0; variant < 4; ++variant) {
    std::vector<std::vector<double>> rows;
    std::vector<LevelResult> levels;
    OgataBanksLevel finest;
    for (int k = 0; k < options.levels; ++k) {
      OgataBanksLevel l =
          run_ogata_banks_level(options, k, static_cast<OgataBanksVariant>(variant));
      levels.push_back(l.result);
      rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                      double(l.substeps), l.result.wall_seconds, l.l2_error, l.max_error, l.c_min,
                      l.c_max, l.balance_error, l.result.passed ? 1.0 : 0.0});
      std::ostringstream m;
      m << "  ogata-banks " << l.variant << " level " << k << ": dp = " << l.result.dp << " m, "
        << l.result.particles << " particles, " << l.result.steps << " steps, "
        << l.result.wall_seconds << " s, L2 error " << 100 * l.l2_error << " %, max |c - c_exact| "
        << l.max_error << ", c in [" << l.c_min << ", " << l.c_max << "], solute balance "
        << l.balance_error;
      core::Log::info(m.str());
      finest = std::move(l);
    }
    const auto orders = convergence_orders(levels);
    for (std::size_t k = 0; k < rows.size(); ++k)
      rows[k].insert(rows[k].end() - 1, k == 0 ? std::nan("") : orders[k - 1]);
    const std::string stem = variant == 0 ? "ogata-banks" : "ogata-banks-" + finest.variant;
    write_table(options.output_dir + "/" + stem + ".csv",
                {"level", "dp [m]", "particles", "steps", "sub-steps per step (most)", "wall [s]",
                 "error (L2 of c - c_exact, relative)", "max |c - c_exact|", "c min", "c max",
                 "solute balance error", "max |q - q_uniform| / q", "observed order", "passed"},
                rows);
    for (std::size_t i = 0; i < finest.x.size(); ++i)
      profile.push_back({double(variant), finest.x[i], finest.c[i], finest.exact[i]});
    met = met && levels.back().passed;
  }
  // The stiff cases: the grid Peclet number 1, 10, 100.
  {
    std::vector<std::vector<double>> rows;
    const double peclet[] = {1, 10, 100};
    int k = 0;
    for (const auto& l : run_peclet_cases(options)) {
      rows.push_back({peclet[k], l.result.dp, double(l.result.particles), double(l.result.steps),
                      l.result.wall_seconds, l.l2_error, l.max_error, l.c_min, l.c_max,
                      l.balance_error});
      std::ostringstream m;
      m << "  ogata-banks grid Peclet " << peclet[k] << ": L2 error " << 100 * l.l2_error
        << " %, c in [" << l.c_min << ", " << l.c_max << "]";
      core::Log::info(m.str());
      // Within [0, 1] to 1e-3 (the bound) at every Peclet number.
      met = met && l.c_min >= -1e-3 && l.c_max <= 1 + 1e-3;
      ++k;
    }
    write_table(options.output_dir + "/ogata-banks-peclet.csv",
                {"grid Peclet v dp / D", "dp [m]", "particles", "steps", "wall [s]",
                 "error (L2 of c - c_exact, relative)", "max |c - c_exact|", "c min", "c max",
                 "solute balance error"},
                rows);
  }
  write_table(options.output_dir + "/ogata-banks-profile.csv",
              {"variant (0 plain, 1 sorption R = 2, 2 decay 1e-4 1/s, 3 flux from heads)", "x [m]",
               "c / c0", "c / c0 exact"},
              profile);
  return met ? 0 : 1;
}

}  // namespace geohazard::pipelines
