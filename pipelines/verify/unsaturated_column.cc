#include "pipelines/verify/unsaturated_column.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/clock.h"
#include "core/log.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "pipelines/verify/rainfall_column.h"
#include "sph/transport.h"

namespace geohazard::pipelines {

namespace {
constexpr double rain = 2e-6;  ///< r of the steady and the solute runs [m/s]
/// The transient run: rain of q_B K_s from t = 0 on a column of 2 m at rest over its water
/// table, alpha = 2 1/m (L* = 4, gentle enough that the dry top still conducts).
constexpr double transient_alpha = 2, transient_height = 2, transient_q = 0.5;
constexpr double transient_time = 0.5;  ///< t* of the comparison
/// Targets at the finest level: the heads within 1 % of the largest suction, the front's L2
/// error within 2 %.
constexpr double head_target = 0.01, solute_target = 0.02;

struct Column {
  std::vector<double> z, psi, c;
};

Column column(const sph::ParticleSet& ps) {
  Column out;
  const double* x = ps.data(sph::Field::position);
  const double* h = ps.data(sph::Field::head);
  const double* c = ps.data(sph::Field::concentration);
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    out.z.push_back(x[2 * i + 1]);
    out.psi.push_back(h[i] - x[2 * i + 1]);
    out.c.push_back(c[i]);
  }
  return out;
}

/// max |psi - exact(z)| / max |exact|.
template <class F>
double head_error(const Column& col, const F& exact) {
  double largest = 0, scale = 0;
  for (std::size_t k = 0; k < col.z.size(); ++k) {
    const double e = exact(col.z[k]);
    largest = std::max(largest, std::abs(col.psi[k] - e));
    scale = std::max(scale, std::abs(e));
  }
  return largest / scale;
}

std::string heads(double top, const std::string& inflow) {
  std::ostringstream m;
  m.precision(17);
  m << "sph.transport.heads=-1, -1, 1, 0.00001: head 0; -1, " << top - 1e-5 << ", 1, " << top + 1
    << ": inflow " << inflow;
  return m.str();
}
}  // namespace

GardnerInfiltration::GardnerInfiltration(double alpha, double height, double q_a, double q_b,
                                         double capacity, double K_s, int terms)
    : alpha_(alpha), L_(alpha * height), q_a_(q_a), q_b_(q_b), tau_(alpha * K_s / capacity) {
  // The n-th root of tan(lambda L) + 2 lambda = 0 lies in ((n - 1/2) pi / L, n pi / L), where
  // tan runs from -infinity to 0: bisection.
  for (int n = 1; n <= terms; ++n) {
    double lo = (n - 0.5) * M_PI / L_ * (1 + 1e-14), hi = n * M_PI / L_ * (1 - 1e-14);
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (std::tan(mid * L_) + 2 * mid < 0 ? lo : hi) = mid;
    }
    lambda_.push_back(0.5 * (lo + hi));
  }
}

double GardnerInfiltration::pressure_head(double z, double t) const {
  const double zs = alpha_ * z, ts = tau_ * t;
  double sum = 0;
  for (const double l : lambda_)
    sum +=
        std::sin(l * zs) * std::sin(l * L_) * std::exp(-l * l * ts) / (1 + L_ / 2 + 2 * l * l * L_);
  const double k = q_b_ - (q_b_ - 1) * std::exp(-zs) -
                   4 * (q_b_ - q_a_) * std::exp((L_ - zs) / 2) * std::exp(-ts / 4) * sum;
  return std::log(k) / alpha_;
}

double flux_inlet_concentration(double x, double t, double v, double D) {
  const double s = 2 * std::sqrt(D * t);
  const double a = (x - v * t) / s, b = (x + v * t) / s;
  // e^(v x / D) erfc(b), directly while neither factor leaves the doubles; beyond, through
  // v x / D - b^2 = -a^2 and the asymptotic series of erfc (b > 25: its terms fall below 1e-15).
  double tail;
  if (v * x / D < 700 && b < 25) {
    tail = std::exp(v * x / D) * std::erfc(b);
  } else {
    const double u = 1 / (2 * b * b);
    tail = std::exp(-a * a) / (b * std::sqrt(M_PI)) *
           (1 - u + 3 * u * u - 15 * u * u * u + 105 * u * u * u * u);
  }
  return 0.5 * std::erfc(a) + std::sqrt(v * v * t / (M_PI * D)) * std::exp(-a * a) -
         0.5 * (1 + v * x / D + v * v * t / D) * tail;
}

UnsaturatedColumnLevel run_unsaturated_column_level(const VerifyOptions& options, int level) {
  const std::string scene_file = options.scenes_dir + "/rain-solute-column.prm";
  const Scene probe(scene_file, {});
  const auto& p = probe.parameters();
  const double H = p.tuples("geometry.tank")[0][3];
  const double n = p.real("sph.transport.porosity");
  const double K = p.real("sph.transport.hydraulic_conductivity");
  const double alpha = p.real("sph.transport.g_a");
  const double alpha_L = p.real("sph.transport.longitudinal_dispersivity");
  const double D_star = p.real("sph.transport.molecular_diffusion");
  const double end = p.real("sph.end_time");
  const double dp = 0.05 / std::pow(2.0, level);
  const std::string tag = "unsaturated-column-level" + std::to_string(level);
  UnsaturatedColumnLevel out;

  // Each run's wall time is the whole run's: the steady state is solved before the first step.
  using Clock = std::chrono::steady_clock;
  // The steady state the solute run starts from (a run of one short step).
  {
    const auto t0 = Clock::now();
    const CaseRun run = run_case(
        options, scene_file,
        {setting("sph.dp", dp), "sph.end_time=1", heads(H, "2e-6"), "output.visual_interval=0"},
        tag + "-steady");
    const Column col = column(run.scene->sph_stage()->particles());
    out.steady = level_result(run, level, dp);
    out.steady.wall_seconds = core::seconds_since(t0);
    out.steady.error =
        head_error(col, [&](double z) { return gardner_steady_head(z, rain / K, alpha); });
    out.steady.passed = out.steady.error <= head_target;
  }

  // The rain on a column at rest: the transient.
  {
    const auto t0 = Clock::now();
    const double t = transient_time * n / (transient_alpha * K);
    const std::string top = setting("", transient_height).substr(1);
    const CaseRun run = run_case(
        options, scene_file,
        {setting("sph.dp", dp), setting("sph.end_time", t),
         setting("sph.transport.g_a", transient_alpha), "sph.transport.k_rel_min=1e-9",
         "sph.transport.water_content_step=0.0005", "sph.transport.boundaries=",
         "geometry.tank=0, 0, 0.1, " + top, "geometry.fluid=0, 0, 0.1, " + top,
         heads(transient_height, "0 @ 0, " + setting("", transient_q * K).substr(1) + " @ 1e-6"),
         "output.visual_interval=0"},
        tag + "-transient");
    const sph::SphStage& stage = *run.scene->sph_stage();
    const auto& ps = stage.particles();
    const GardnerInfiltration exact(transient_alpha, transient_height, 0, transient_q, n, K);
    out.transient = level_result(run, level, dp);
    out.transient.wall_seconds = core::seconds_since(t0);
    out.transient.error =
        head_error(column(ps), [&](double z) { return exact.pressure_head(z, t); });
    out.transient.passed = out.transient.error <= head_target;
    // The water at rest: theta = n exp(-alpha z) (the steady state of no rain is h = 0).
    const auto& transport = dynamic_cast<const sph::TransportModule&>(stage.module(0));
    const double* x = ps.data(sph::Field::position);
    const double* m = ps.data(sph::Field::mass);
    const double* rho = ps.data(sph::Field::density);
    double start = 0;
    for (std::size_t i = 0; i < ps.n_active(); ++i)
      if (ps.kind()[i] == sph::Kind::fluid)
        start += m[i] / rho[i] * n * std::exp(-transient_alpha * x[2 * i + 1]);
    const auto& w = transport.water_balance();
    out.water_balance_error =
        std::abs(transport.water(ps) - start - (w.in - w.out + w.walls)) / w.in;
    out.flow_substeps = transport.most_flow_substeps();
    out.picard_iterations = transport.most_picard_iterations();
  }

  // The solute front in the steady flow's uniform upper part.
  {
    const auto t0 = Clock::now();
    const CaseRun run = run_case(
        options, scene_file, {setting("sph.dp", dp), heads(H, "2e-6"), "output.visual_interval=0"},
        tag + "-solute");
    const sph::SphStage& stage = *run.scene->sph_stage();
    const auto& ps = stage.particles();
    const Column col = column(ps);
    const double theta = n * rain / K, v = rain / theta, D = alpha_L * v + D_star;
    double e2 = 0, x2 = 0;
    for (std::size_t k = 0; k < col.z.size(); ++k) {
      if (col.z[k] < 0.5 * H) continue;
      const double exact = flux_inlet_concentration(H - col.z[k], end, v, D);
      e2 += (col.c[k] - exact) * (col.c[k] - exact);
      x2 += exact * exact;
    }
    out.solute = level_result(run, level, dp);
    out.solute.wall_seconds = core::seconds_since(t0);
    out.solute.error = std::sqrt(e2 / x2);
    out.solute.passed = out.solute.error <= solute_target;
    const auto& transport = dynamic_cast<const sph::TransportModule&>(stage.module(0));
    const auto& b = transport.balance();
    out.solute_balance_error =
        std::abs(transport.solute(ps) - transport.initial_solute() - (b.in - b.out - b.decayed)) /
        b.in;
  }
  return out;
}

int verify_unsaturated_column(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  std::vector<LevelResult> steady, transient, solute;
  for (int k = 0; k < options.levels; ++k) {
    const UnsaturatedColumnLevel l = run_unsaturated_column_level(options, k);
    steady.push_back(l.steady);
    transient.push_back(l.transient);
    solute.push_back(l.solute);
    std::ostringstream m;
    m << "  unsaturated-column level " << k << ": dp = " << l.steady.dp << " m, "
      << l.steady.particles << " particles; steady head error " << 100 * l.steady.error << " % ("
      << l.steady.wall_seconds << " s), transient " << 100 * l.transient.error << " % ("
      << l.transient.wall_seconds << " s, " << l.flow_substeps << " hydraulic sub-steps at most, "
      << "water balance " << l.water_balance_error << "), solute front " << 100 * l.solute.error
      << " % (" << l.solute.wall_seconds << " s, solute balance " << l.solute_balance_error << ")";
    core::Log::info(m.str());
    rows.push_back({double(k), l.steady.dp, double(l.steady.particles), l.steady.wall_seconds,
                    l.steady.error, l.transient.wall_seconds, double(l.transient.steps),
                    double(l.flow_substeps), l.transient.error, l.water_balance_error,
                    l.solute.wall_seconds, double(l.solute.steps), l.solute.error,
                    l.solute_balance_error});
  }
  const auto o1 = convergence_orders(steady), o2 = convergence_orders(transient),
             o3 = convergence_orders(solute);
  for (std::size_t k = 0; k < rows.size(); ++k)
    for (const auto* o : {&o1, &o2, &o3}) rows[k].push_back(k == 0 ? std::nan("") : (*o)[k - 1]);
  write_table(
      options.output_dir + "/unsaturated-column.csv",
      {"level", "dp [m]", "particles", "steady wall [s]", "steady head error", "transient wall [s]",
       "transient steps", "hydraulic sub-steps (most per step)", "transient head error",
       "water balance error", "solute wall [s]", "solute steps", "solute front L2 error",
       "solute balance error", "steady order", "transient order", "solute order"},
      rows);
  return steady.back().passed && transient.back().passed && solute.back().passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
