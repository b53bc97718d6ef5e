// Steady rain on an unsaturated column: the two-phase soil's pressure-head profile against the
// closed form of steady infiltration into Gardner's soil and against the FEM stage's steady
// seepage of the same column.
#include "pipelines/verify/rainfall_column.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

#include "core/log.h"
#include "fem_init/fem_stage.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "sph/soil.h"
#include "sph/sph_stage.h"

namespace geohazard::pipelines {

namespace {
/// The target: the pressure-head profile within 2 % (of the head at the top) of the
/// FEM stage's, and here also of the closed form.
constexpr double target = 0.02;
/// The profile is taken as steady when it changes by less than 1e-3 of the top's head over
/// this last part of the run [s].
constexpr double settle_window = 2.0;
constexpr double steady_target = 1e-3;
/// The run's end with van Genuchten's soil [s] (the scene's 15 s for Gardner's).
constexpr double van_genuchten_end_time = 45;

/// psi = u / gamma_w and z of every soil particle.
struct Profile {
  std::vector<double> z, psi;
};

Profile profile(const sph::ParticleSet& ps, double gamma_w) {
  Profile p;
  const int D = ps.dim();
  const double* x = ps.data(sph::Field::position);
  const double* u = ps.data(sph::Field::pore_pressure);
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    p.z.push_back(x[D * i + D - 1]);
    p.psi.push_back(u[i] / gamma_w);
  }
  return p;
}
}  // namespace

double gardner_steady_head(double z, double rain_over_k, double alpha) {
  return std::log(rain_over_k + (1 - rain_over_k) * std::exp(-alpha * z)) / alpha;
}

namespace {
/// van Genuchten's soil in both stages: g_a = 1 1/m, g_n = 2, g_l = 0.5 (the defaults).
const char* const fem_van_genuchten =
    "fem.materials=soil: rho = 2000, E = 3e7, nu = 0.3, k_h = 1e-5, k_v = 1e-5, hydraulic = "
    "van_genuchten, g_a = 1, g_n = 2, g_l = 0.5, k_rel_min = 1e-9";
const std::vector<std::string> sph_van_genuchten = {
    "sph.soil.retention=van_genuchten", "sph.soil.g_a=1", "sph.soil.g_n=2", "sph.soil.g_l=0.5"};
const char* soil_name(RainfallSoil soil) {
  return soil == RainfallSoil::gardner ? "" : "-van-genuchten";
}
}  // namespace

std::vector<double> rainfall_column_fem_heads(const VerifyOptions& options, RainfallSoil soil) {
  std::vector<std::string> overrides = {"fem.refinements=3"};
  if (soil == RainfallSoil::van_genuchten) overrides.push_back(fem_van_genuchten);
  const FemCaseRun run = run_fem_case(options, "gardner-column.prm", overrides,
                                      std::string("rainfall-column-fem") + soil_name(soil));
  return run.scene->fem_stage()->nodal_heads();
}

RainfallColumnLevel run_rainfall_column_level(const VerifyOptions& options, int level,
                                              const std::vector<double>& fem_heads,
                                              RainfallSoil soil) {
  const std::string name =
      std::string("rainfall-column") + soil_name(soil) + "-level" + std::to_string(level);
  const bool closed_form = soil == RainfallSoil::gardner;
  const std::string scene_file = options.scenes_dir + "/rainfall-column.prm";
  const double dp = 0.25 / std::pow(2.0, level);
  double end_time = 0, rain_over_k = 0, alpha = 0, gamma_w = 0, rain_on_width = 0;
  {
    Scene s(scene_file, {setting("sph.dp", dp)});
    const auto& prm = s.parameters();
    const auto block = prm.tuples("geometry.fluid").front();
    rain_on_width = prm.real("sph.soil.rainfall") * (block[2] - block[0]);
    end_time = prm.real("sph.end_time");
    rain_over_k = prm.real("sph.soil.rainfall") / prm.real("sph.soil.hydraulic_conductivity");
    alpha = prm.real("sph.soil.g_a");
    gamma_w = prm.real("sph.soil.pore_fluid_density") * prm.real("sph.gravity");
  }
  // The FEM's psi = h - y against y, the nodes of each height averaged (the column is 1D).
  std::map<double, std::pair<double, int>> rows;
  for (std::size_t i = 0; i + 2 < fem_heads.size(); i += 3) {
    auto& r = rows[fem_heads[i + 1]];
    r.first += fem_heads[i + 2] - fem_heads[i + 1];
    r.second += 1;
  }
  std::vector<double> fem_z, fem_psi;
  for (const auto& [y, r] : rows) {
    fem_z.push_back(y);
    fem_psi.push_back(r.first / r.second);
  }

  Profile before;
  std::vector<std::string> overrides = {setting("sph.dp", dp),
                                        "output.fields=velocity, stress, pore_pressure, id"};
  if (!closed_form) {
    // Its wet state holds more water (S from 0.32 to 0.75 at mid-height, against Gardner's
    // e^-5 to 0.1): the wetting front, r / (n dS), takes about three times as long.
    end_time = van_genuchten_end_time;
    overrides.push_back(setting("sph.end_time", end_time));
    overrides.insert(overrides.end(), sph_van_genuchten.begin(), sph_van_genuchten.end());
  }
  const CaseRun run =
      run_case(options, scene_file, overrides, name, {end_time - settle_window},
               [&](double, const sph::ParticleSet& ps) { before = profile(ps, gamma_w); });
  const Profile after = profile(run.scene->sph_stage()->particles(0), gamma_w);
  RainfallColumnLevel out;
  double top = -1e300;
  for (double z : after.z) top = std::max(top, z);
  out.psi_top_exact =
      closed_form ? gardner_steady_head(top, rain_over_k, alpha) : interpolate(fem_z, fem_psi, top);
  const double scale = std::abs(out.psi_top_exact);
  double error = 0, fem = 0, top_sum = 0;
  int top_count = 0;
  for (std::size_t i = 0; i < after.z.size(); ++i) {
    const double z = after.z[i], psi = after.psi[i];
    const double f = interpolate(fem_z, fem_psi, z);
    if (!std::isnan(f)) fem = std::max(fem, std::abs(psi - f));
    error = closed_form
                ? std::max(error, std::abs(psi - gardner_steady_head(z, rain_over_k, alpha)))
                : fem;
    if (z > top - 0.5 * dp) {
      top_sum += psi;
      ++top_count;
    }
  }
  for (std::size_t i = 0; i < std::min(before.psi.size(), after.psi.size()); ++i)
    out.steady_change = std::max(out.steady_change, std::abs(after.psi[i] - before.psi[i]));
  out.steady_change /= scale;
  out.psi_top = top_count > 0 ? top_sum / top_count : 0.0;
  out.fem_difference = fem / scale;
  out.result = level_result(run, level, dp);
  out.result.error = error / scale;
  out.result.passed = !before.psi.empty() && out.result.error <= target &&
                      out.fem_difference <= target && out.steady_change <= steady_target;
  const nlohmann::json report = run.scene->sph_stage()->module(0).report();
  out.flow_substeps = report.value("flow sub-steps per step, mean", 0.0);
  out.discharge_ratio =
      report.value("discharge through the drained walls at the end [m2/s]", 0.0) / rain_on_width;
  out.result.passed = out.result.passed && std::abs(out.discharge_ratio - 1) <= steady_target;
  return out;
}

ClosedColumnBalance run_closed_rainfall_column(const VerifyOptions& options, int level,
                                               double time) {
  const std::string scene_file = options.scenes_dir + "/rainfall-column.prm";
  const double dp = 0.25 / std::pow(2.0, level);
  double rain = 0, width = 0;
  {
    Scene s(scene_file, {setting("sph.dp", dp)});
    rain = s.parameters().real("sph.soil.rainfall");
    const auto block = s.parameters().tuples("geometry.fluid").front();
    width = block[2] - block[0];
  }
  const sph::SoilModule* soil = nullptr;
  auto water = [&](const sph::ParticleSet& ps) {
    const std::int32_t* material = ps.material();
    const double* u = ps.data(sph::Field::pore_pressure);
    const double* m = ps.data(sph::Field::mass);
    const double* rho = ps.data(sph::Field::density);
    double sum = 0;
    for (std::size_t i = 0; i < ps.n_active(); ++i)
      if (ps.kind()[i] == sph::Kind::fluid)
        sum += soil->water_content(soil->materials()[material[i]], u[i]) * m[i] / rho[i];
    return sum;
  };
  double start = 0;
  const CaseRun run = run_case(
      options, scene_file,
      {setting("sph.dp", dp), setting("sph.end_time", time), "sph.soil.drained_walls="},
      "rainfall-column-closed-level" + std::to_string(level), {0.0},
      [&](double, const sph::ParticleSet& ps) { start = water(ps); },
      [&](sph::SphStage& stage) { soil = dynamic_cast<const sph::SoilModule*>(&stage.module(0)); });
  return {water(run.scene->sph_stage()->particles(0)) - start, rain * width * time};
}

namespace {
int verify_rainfall_soil(const VerifyOptions& options, RainfallSoil soil) {
  const std::vector<double> fem_heads = rainfall_column_fem_heads(options, soil);
  const bool closed_form = soil == RainfallSoil::gardner;
  if (closed_form) {
    const ClosedColumnBalance b = run_closed_rainfall_column(options, 0, 2.0);
    std::ostringstream m;
    m << "  rainfall-column closed at its base, 2 s of rain: the water gained " << b.gain
      << " m3/m against the rain's " << b.rain << " m3/m (" << 100 * (b.gain / b.rain - 1) << " %)";
    core::Log::info(m.str());
  }
  std::vector<std::vector<double>> rows;
  bool passed = false;
  for (int k = 0; k < options.levels; ++k) {
    const RainfallColumnLevel l = run_rainfall_column_level(options, k, fem_heads, soil);
    passed = l.result.passed;
    rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                    l.result.wall_seconds, l.result.error, l.fem_difference, l.psi_top,
                    l.psi_top_exact, l.steady_change, l.discharge_ratio, l.flow_substeps,
                    l.result.passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  rainfall-column" << soil_name(soil) << " level " << k << ": dp = " << l.result.dp
      << " m, " << l.result.particles << " particles, " << l.result.steps << " steps ("
      << l.flow_substeps << " flow sub-steps each), " << l.result.wall_seconds << " s; psi";
    if (closed_form)
      m << " within " << 100 * l.result.error << " % of |psi_top| of the closed form,";
    m << " within " << 100 * l.fem_difference << " % of the FEM stage's; psi at the top "
      << l.psi_top << " m (" << (closed_form ? "closed form " : "FEM ") << l.psi_top_exact
      << " m); changing by " << 100 * l.steady_change << " % over the last " << settle_window
      << " s; the discharge through the base " << l.discharge_ratio << " of the rain";
    core::Log::info(m.str());
  }
  write_table(
      options.output_dir + "/rainfall-column" + soil_name(soil) + ".csv",
      {"level", "dp [m]", "particles", "steps", "wall [s]",
       closed_form ? "error max|psi - psi_exact|/|psi_top|" : "error max|psi - psi_FEM|/|psi_top|",
       "max|psi - psi_FEM|/|psi_top|", "psi top row [m]",
       closed_form ? "psi_exact top [m]" : "psi_FEM top [m]", "change over the last 2 s /|psi_top|",
       "discharge through the base / (r b)", "flow sub-steps per step", "passed"},
      rows);
  return passed ? 0 : 1;
}
}  // namespace

int verify_rainfall_column(const VerifyOptions& options) {
  const int gardner = verify_rainfall_soil(options, RainfallSoil::gardner);
  return std::max(gardner, verify_rainfall_soil(options, RainfallSoil::van_genuchten));
}

}  // namespace geohazard::pipelines
