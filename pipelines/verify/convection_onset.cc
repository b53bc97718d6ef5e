#include "pipelines/verify/convection_onset.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/hdf5_file.h"
#include "core/log.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "sph/transport.h"

namespace geohazard::pipelines {

namespace {
/// The perturbation's amplitude at t = 0 [c_0]: small enough that the fitted window stays
/// linear (A below 1e-3 at its end).
constexpr double eps = 1e-4;
/// The fitted window in units of H^2 / D: after the other modes of the start have decayed
/// (by e^-5 at the least against the first mode) and before the end of the run.
constexpr double tau_from = 0.1, tau_to = 0.2;
constexpr int samples = 11;
/// Target: the rate within 2 % of its scale 2 pi^2 D / H^2 at the finest level.
constexpr double target = 0.02;

/// The head fixed on the two wall particles of the top at the middle of the box (its head
/// fixes the level of the heads): there the first mode's head is that of the conduction
/// state, so no water crosses, and the box stays symmetric.
std::string head_box(double x_mid, double top, double dp) {
  std::ostringstream m;
  m.precision(17);
  m << "sph.transport.heads=" << x_mid - dp << ", " << top - 1e-5 << ", " << x_mid + dp << ", "
    << top + 1 << ": head 0";
  return m.str();
}
}  // namespace

double convection_growth_rate(double rayleigh, double D, double H) {
  return D / (H * H) * (rayleigh / 2 - 2 * M_PI * M_PI);
}

ConvectionOnsetLevel run_convection_onset_level(const VerifyOptions& options, int level,
                                                double factor) {
  const std::string scene_file = options.scenes_dir + "/convection-onset.prm";
  const Scene probe(scene_file, {});
  const auto& p = probe.parameters();
  const auto tank = p.tuples("geometry.tank")[0];
  const double x0 = tank[0], z0 = tank[1], H = tank[3] - tank[1], W = tank[2] - tank[0];
  if (std::abs(W - H) > 1e-9 * H)
    throw core::InputError(scene_file, "geometry.tank",
                           "the onset case's first mode cos(pi x / H) sin(pi z / H) and its rate "
                           "are those of a square box; the tank is " +
                               std::to_string(W) + " m x " + std::to_string(H) + " m");
  const double dp = H / 20 / std::pow(2.0, level);
  const double n = p.real("sph.transport.porosity");
  const double D = p.real("sph.transport.molecular_diffusion");
  const double beta =
      p.real("sph.transport.solute_density") / p.real("sph.transport.fluid_density") - 1;
  const double Ra = factor * 4 * M_PI * M_PI;
  const double K = Ra * n * D / (beta * H);
  const double T = H * H / D;
  auto mode = [&](double x, double z) {
    return std::cos(M_PI * (x - x0) / H) * std::sin(M_PI * (z - z0) / H);
  };

  // The start: the conduction profile with the perturbation, as a particle file of the lattice.
  std::ostringstream name;
  name << "convection-onset-level" << level << "-ra" << factor;
  const std::string file = options.output_dir + "/runs/" + name.str() + ".h5";
  std::filesystem::create_directories(options.output_dir + "/runs");
  {
    std::vector<double> x, c;
    const long nx = std::lround(W / dp), nz = std::lround(H / dp);
    for (long j = 0; j < nz; ++j)
      for (long i = 0; i < nx; ++i) {
        const double xi = x0 + (i + 0.5) * dp, zi = z0 + (j + 0.5) * dp;
        x.insert(x.end(), {xi, zi});
        c.push_back((zi - z0) / H + eps * mode(xi, zi));
      }
    core::Hdf5Writer w(file);
    w.write("position", x);
    w.write("concentration", c);
    w.close();
  }

  // The amplitude of the first mode at each sample: the projection of c - z / H on it.
  std::vector<double> times, log_amplitude;
  const sph::SphStage* stage_seen = nullptr;
  auto observe = [&](double, const sph::ParticleSet& ps) {
    const double* x = ps.data(sph::Field::position);
    const double* c = ps.data(sph::Field::concentration);
    double a = 0, norm = 0;
    for (std::size_t i = 0; i < ps.n_active(); ++i) {
      if (ps.kind()[i] != sph::Kind::fluid) continue;
      const double phi = mode(x[2 * i], x[2 * i + 1]);
      a += (c[i] - (x[2 * i + 1] - z0) / H) * phi;
      norm += phi * phi;
    }
    times.push_back(stage_seen->time());
    log_amplitude.push_back(std::log(std::abs(a / norm)));
  };
  std::vector<double> at;
  for (int k = 0; k < samples; ++k)
    at.push_back(T * (tau_from + (tau_to - tau_from) * k / (samples - 1)));
  const CaseRun run = run_case(
      options, scene_file,
      {setting("sph.dp", dp), "geometry.fluid=", "geometry.particle_file=" + file,
       setting("sph.transport.hydraulic_conductivity", K), setting("sph.end_time", tau_to * T),
       head_box(x0 + 0.5 * W, z0 + H, dp), "output.visual_interval=0"},
      name.str(), at, observe, [&](sph::SphStage& stage) { stage_seen = &stage; });

  // The least-squares line through (t, ln A).
  const double m = static_cast<double>(times.size());
  double st = 0, sy = 0, stt = 0, sty = 0;
  for (std::size_t k = 0; k < times.size(); ++k) {
    st += times[k];
    sy += log_amplitude[k];
    stt += times[k] * times[k];
    sty += times[k] * log_amplitude[k];
  }
  ConvectionOnsetLevel out;
  out.rayleigh = Ra;
  out.sigma = (m * sty - st * sy) / (m * stt - st * st);
  const double intercept = (sy - out.sigma * st) / m;
  for (std::size_t k = 0; k < times.size(); ++k)
    out.fit_residual =
        std::max(out.fit_residual, std::abs(log_amplitude[k] - intercept - out.sigma * times[k]));
  out.sigma_exact = convection_growth_rate(Ra, D, H);

  // The end state: the range of c and the solute balance.
  const sph::SphStage& stage = *run.scene->sph_stage();
  const auto& ps = stage.particles();
  const double* c = ps.data(sph::Field::concentration);
  out.c_min = 1e300;
  out.c_max = -1e300;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    out.c_min = std::min(out.c_min, c[i]);
    out.c_max = std::max(out.c_max, c[i]);
  }
  const auto& transport = dynamic_cast<const sph::TransportModule&>(stage.module(0));
  const auto& b = transport.balance();
  out.balance_error =
      std::abs(transport.solute(ps) - transport.initial_solute() - (b.in - b.out - b.decayed)) /
      transport.initial_solute();
  out.result = level_result(run, level, dp);
  out.result.error =
      std::abs(out.sigma - out.sigma_exact) / convection_growth_rate(8 * M_PI * M_PI, D, H);
  out.result.passed = out.result.error <= target;
  return out;
}

int verify_convection_onset(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  bool passed = true;
  for (const double factor : {2.0, 0.5}) {
    std::vector<LevelResult> levels;
    std::vector<std::vector<double>> case_rows;
    for (int k = 0; k < options.levels; ++k) {
      const ConvectionOnsetLevel l = run_convection_onset_level(options, k, factor);
      levels.push_back(l.result);
      case_rows.push_back({factor, double(k), l.result.dp, double(l.result.particles),
                           double(l.result.steps), l.result.wall_seconds, l.sigma, l.sigma_exact,
                           l.result.error, l.fit_residual, l.c_min, l.c_max, l.balance_error,
                           l.result.passed ? 1.0 : 0.0});
      std::ostringstream m;
      m << "  convection-onset Ra = " << factor << " Ra_c, level " << k << ": dp = " << l.result.dp
        << " m, " << l.result.particles << " particles, " << l.result.steps << " steps, "
        << l.result.wall_seconds << " s, sigma " << l.sigma << " 1/s against " << l.sigma_exact
        << " (error " << 100 * l.result.error << " % of 2 pi^2 D / H^2), fit residual "
        << l.fit_residual << ", c in [" << l.c_min << ", " << l.c_max << "]";
      core::Log::info(m.str());
    }
    passed = passed && levels.back().passed;
    const auto orders = convergence_orders(levels);
    for (std::size_t k = 0; k < case_rows.size(); ++k)
      case_rows[k].insert(case_rows[k].end() - 1, k == 0 ? std::nan("") : orders[k - 1]);
    rows.insert(rows.end(), case_rows.begin(), case_rows.end());
  }
  write_table(
      options.output_dir + "/convection-onset.csv",
      {"Ra / Ra_c", "level", "dp [m]", "particles", "steps", "wall [s]", "sigma [1/s]",
       "sigma exact [1/s]", "error (|sigma - exact| / (2 pi^2 D / H^2))", "fit residual of ln A",
       "c min", "c max", "solute balance error", "observed order", "passed"},
      rows);
  return passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
