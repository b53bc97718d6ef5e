// Terzaghi's consolidation: the excess pore pressure of a loaded column draining through its
// top, against the series solution.
#include "pipelines/verify/terzaghi.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>

#include "core/hdf5_file.h"
#include "core/log.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "sph/sph_stage.h"

namespace geohazard::pipelines {

namespace {
constexpr double pi = 3.14159265358979323846;
/// Targets of the issue: U(T_v) within 2 %, the isochrones within 3 % (of u0).
constexpr double degree_target = 0.02;
constexpr double isochrone_target = 0.03;
const std::vector<double> observed_tv = {0.1, 0.2, 0.5, 1.0};
const std::vector<double> isochrone_depths = {0.25, 0.5, 0.75, 1.0};
/// The saturated column at rest: sigma'_v = -gamma' z within 2 % of the overburden gamma_sat z
/// below the top three layers (the dry K0 column's bound: the SPH error is one of the total
/// stress, u being hydrostatic to 0.2 %), u hydrostatic within 1 % of gamma_w H, after this
/// time [s].
constexpr double saturated_stress_target = 0.02;
constexpr double saturated_pore_target = 0.01;
constexpr double saturated_column_time = 0.5;
/// T_v of the end of the pond column: the excess left from u0 decays as exp(-pi^2 T_v / 4),
/// 6e-4 of (u_s - u0) by then.
constexpr double pond_column_tv = 3.0;
/// The free water over the column stays hydrostatic within 2 % of its pressure on the soil (the
/// water-on-soil case's bound) below its top two layers.
constexpr double free_water_target = 0.02;
}  // namespace

double terzaghi_excess(double zeta, double tv) {
  double sum = 0;
  for (int m = 0; m < 100000; ++m) {
    const double M = pi * (2 * m + 1) / 2;
    const double term = 2 / M * std::sin(M * zeta) * std::exp(-M * M * tv);
    sum += term;
    if (std::abs(2 / M * std::exp(-M * M * tv)) < 1e-12) break;
  }
  return sum;
}

double terzaghi_degree(double tv) {
  double sum = 0;
  for (int m = 0; m < 100000; ++m) {
    const double M = pi * (2 * m + 1) / 2;
    const double term = 2 / (M * M) * std::exp(-M * M * tv);
    sum += term;
    if (term < 1e-14) break;
  }
  return 1 - sum;
}

namespace {
/// The scene's column and material, and the column written as a particle file at t = 0+ of a
/// load q on its drained top: the effective stress of the buoyant weight plus the skeleton's
/// share of q, and u = gamma_w depth + u0 with the undrained u0 = q K_f / (M + K_f).
struct Column {
  double dp = 0, H = 0, top = 0, g = 0, rho = 0, rho_w = 0, M = 0, k0 = 0, k_f = 0, k = 0;
  double gamma_w = 0, c_v = 0, q = 0, u0 = 0;
  double x0 = 0, width = 0;  ///< the column block's left side and width [m]
  std::string scene_file, file;
};

/// The scene's soil at level k (dp = 0.04 m / 2^k): its material, the column block's height
/// and top, and the scene's load q (surface_pressure) into c.q.
Column scene_column(const VerifyOptions& options, int level) {
  Column c;
  c.dp = 0.04 / std::pow(2.0, level);
  c.scene_file = options.scenes_dir + "/terzaghi.prm";
  double E = 0, nu = 0;
  Scene s(c.scene_file, {setting("sph.dp", c.dp)});
  const auto& prm = s.parameters();
  const std::vector<double> block = prm.tuples("geometry.fluid").front();
  c.g = prm.real("sph.gravity");
  c.rho = prm.real("sph.soil.density");
  c.rho_w = prm.real("sph.soil.pore_fluid_density");
  E = prm.real("sph.soil.youngs_modulus");
  nu = prm.real("sph.soil.poisson_ratio");
  c.k_f = prm.real("sph.soil.pore_fluid_bulk_modulus");
  c.k = prm.real("sph.soil.hydraulic_conductivity");
  c.q = prm.real("sph.soil.surface_pressure");
  c.H = block[3] - block[1];
  c.top = block[3];
  c.x0 = block[0];
  c.width = block[2] - block[0];
  c.M = E * (1 - nu) / ((1 + nu) * (1 - 2 * nu));  // oedometric modulus
  c.k0 = nu / (1 - nu);
  c.gamma_w = c.rho_w * c.g;
  c.c_v = c.k / (c.gamma_w * (1 / c.M + 1 / c.k_f));
  return c;
}

/// The settings of a water body over the soil: the water module's numerics of the
/// water-on-soil case, with its pressure among the visual fields.
std::vector<std::string> free_water_settings() {
  return {"sph.modules=soil, water",
          "sph.water.sound_speed_factor=20",
          "sph.water.alpha_pi=0.02",
          "sph.water.delta=0.1",
          "sph.water.wall_slip=free_slip",
          "output.fields=velocity, stress, pore_pressure, pressure, id"};
}

/// consolidated: the load q carried by the skeleton alone, u hydrostatic (its drained state).
Column write_column(const VerifyOptions& options, int level, const std::string& name, bool loaded,
                    double load = -1, bool consolidated = false) {
  Column c = scene_column(options, level);
  c.q = !loaded ? 0.0 : load >= 0 ? load : c.q;
  c.u0 = consolidated ? 0.0 : c.q * c.k_f / (c.M + c.k_f);
  const double d_sigma = c.q - c.u0;  // the skeleton's share of the undrained load [Pa]
  c.file = options.output_dir + "/runs/" + name + "-column.h5";
  std::filesystem::create_directories(options.output_dir + "/runs");
  std::vector<double> x, stress, u;
  const long nx = std::lround(c.width / c.dp), nz = std::lround(c.H / c.dp);
  for (long j = 0; j < nz; ++j)
    for (long i = 0; i < nx; ++i) {
      const double y = c.top - c.H + (j + 0.5) * c.dp, depth = c.top - y;
      x.push_back(c.x0 + (i + 0.5) * c.dp);
      x.push_back(y);
      const double sv = -((c.rho - c.rho_w) * c.g * depth + d_sigma);
      for (double v : {c.k0 * sv, sv, c.k0 * sv, 0.0, 0.0, 0.0}) stress.push_back(v);
      u.push_back(c.gamma_w * depth + c.u0);
    }
  core::Hdf5Writer w(c.file);
  w.write("position", x);
  w.write("stress", stress);
  w.write("pore_pressure", u);
  w.close();
  return c;
}

/// The overrides that run the scene on the column's particle file.
/// A column whose flow has settled, against u = gamma_w z + u_s and sigma'_v = -gamma' z.
struct SettledColumn {
  double pore_miss = 0;      ///< max |u - gamma_w z - u_s|, every particle [Pa]
  double stress_error = 0;   ///< max |sigma'_v - gamma' z| / (gamma_sat z), z >= 3 dp [-]
  double buoyant_error = 0;  ///< the same / (gamma' z) [-]
};

SettledColumn settled_column(const Column& c, const sph::ParticleSet& ps, double u_s) {
  const double* x = ps.data(sph::Field::position);
  const double* s = ps.data(sph::Field::stress);
  const double* u = ps.data(sph::Field::pore_pressure);
  const double gamma_buoyant = (c.rho - c.rho_w) * c.g;
  SettledColumn out;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    const double depth = c.top - x[2 * i + 1];
    out.pore_miss = std::max(out.pore_miss, std::abs(u[i] - c.gamma_w * depth - u_s));
    if (depth < 3 * c.dp) continue;  // below the top three layers, as the K0 column
    const double effective = s[6 * i + 1] + u[i], exact = -gamma_buoyant * depth;
    const double miss = std::abs(effective - exact);
    out.stress_error = std::max(out.stress_error, miss / (c.rho * c.g * depth));
    out.buoyant_error = std::max(out.buoyant_error, miss / std::abs(exact));
  }
  return out;
}

std::vector<std::string> column_overrides(const Column& c, double end_time) {
  return {setting("sph.dp", c.dp), "geometry.fluid=", "geometry.particle_file=" + c.file,
          "sph.soil.initial_stress=file", "output.fields=velocity, stress, pore_pressure, id",
          setting("sph.soil.surface_pressure", c.q), setting("sph.end_time", end_time)};
}
}  // namespace

TerzaghiLevel run_terzaghi_level(const VerifyOptions& options, int level) {
  const std::string name = "terzaghi-level" + std::to_string(level);
  const Column col = write_column(options, level, name, true);
  const double dp = col.dp, H = col.H, top = col.top, gamma_w = col.gamma_w, c_v = col.c_v;
  TerzaghiLevel out;
  out.u0 = col.u0;
  const double s_final = out.u0 * H / col.M;  // settlement from the undrained state to the drained

  std::vector<double> times;
  for (double tv : observed_tv) times.push_back(tv * H * H / c_v);
  auto observer = [&](double t, const sph::ParticleSet& ps) {
    const double* x = ps.data(sph::Field::position);
    const double* x0 = ps.data(sph::Field::initial_position);
    const double* u = ps.data(sph::Field::pore_pressure);
    double surface = -1e300;
    for (std::size_t i = 0; i < ps.n_active(); ++i)
      if (ps.kind()[i] == sph::Kind::fluid) surface = std::max(surface, x[2 * i + 1]);
    surface += 0.5 * dp;
    // Rows by their initial depth: mean depth now and mean u_e.
    std::map<long, std::array<double, 3>> rows;  // depth sum, u_e sum, count
    double ue_sum = 0, top_settlement = 0, top_count = 0;
    std::size_t count = 0;
    for (std::size_t i = 0; i < ps.n_active(); ++i) {
      if (ps.kind()[i] != sph::Kind::fluid) continue;
      const double depth = surface - x[2 * i + 1];
      const double ue = u[i] - gamma_w * depth;
      const long row = std::lround((top - x0[2 * i + 1]) / dp - 0.5);
      auto& r = rows[row];
      r[0] += depth;
      r[1] += ue;
      r[2] += 1;
      ue_sum += ue;
      ++count;
      if (row == 0) {
        top_settlement += x0[2 * i + 1] - x[2 * i + 1];
        top_count += 1;
      }
    }
    const double tv = c_v * t / (H * H);
    out.tv.push_back(tv);
    out.u_pore.push_back(1 - ue_sum / double(count) / out.u0);
    out.u_settlement.push_back(top_settlement / top_count / s_final);
    out.u_exact.push_back(terzaghi_degree(tv));
    std::vector<double> depth, ue;
    for (const auto& [row, r] : rows) {
      depth.push_back(r[0] / r[2]);
      ue.push_back(r[1] / r[2] / out.u0);
    }
    std::vector<double> iso;
    for (double zeta : isochrone_depths) {
      // Below the last row's centre the gradient vanishes at the impermeable base: its value.
      const double z = std::min(zeta * H, depth.back());
      iso.push_back(interpolate(depth, ue, z));
    }
    out.isochrone.push_back(iso);
  };
  const CaseRun run = run_case(options, col.scene_file,
                               column_overrides(col, times.back() * (1 + 1e-9)),
                               name, times, observer);
  const nlohmann::json report = run.scene->sph_stage()->module(0).report();
  out.flow_substeps = report.value("flow sub-steps per step, mean", 0.0);
  out.flow_substeps_max = report.value("flow sub-steps per step, most", 0.0);
  out.result = level_result(run, level, dp);
  out.dt = out.result.steps > 0 ? times.back() / double(out.result.steps) : 0.0;
  for (std::size_t k2 = 0; k2 < out.tv.size(); ++k2) {
    const double exact = out.u_exact[k2];
    out.degree_error = std::max(out.degree_error, std::abs(out.u_pore[k2] - exact) / exact);
    out.settlement_error =
        std::max(out.settlement_error, std::abs(out.u_settlement[k2] - exact) / exact);
    for (std::size_t c = 0; c < isochrone_depths.size(); ++c) {
      const double series = terzaghi_excess(isochrone_depths[c], out.tv[k2]);
      out.isochrone_error =
          std::max(out.isochrone_error, std::abs(out.isochrone[k2][c] - series));
    }
  }
  out.result.error = std::max({out.degree_error, out.settlement_error, out.isochrone_error});
  out.result.passed = out.tv.size() == observed_tv.size() &&
                      out.degree_error <= degree_target &&
                      out.settlement_error <= degree_target &&
                      out.isochrone_error <= isochrone_target;
  return out;
}

HeadRiseLevel run_head_rise_level(const VerifyOptions& options, int level) {
  const std::string name = "head-rise-level" + std::to_string(level);
  // The consolidated column under the scene's load, its top impermeable, its base a drained
  // wall at the head of the hydrostatic state (the column's top), raised by rise at t1.
  const Column col = write_column(options, level, name, true, -1, true);
  const double H = col.H, top = col.top, base = top - H, gamma_w = col.gamma_w, c_v = col.c_v;
  const double rise = 0.3, t1 = 0.05 * H * H / c_v;
  std::ostringstream walls;
  walls.precision(17);
  walls << "sph.soil.drained_walls=-1, -1, " << col.x0 + col.width + 1 << ", " << base + 1e-5
        << ": head " << top << " @ 0, " << top << " @ " << t1 << ", " << top + rise << " @ " << t1;
  HeadRiseLevel out;
  out.rise = rise;
  // The state just before the rise is the reference of each particle's u: the column on the
  // SPH lattice settles a little from the file's state (the lattice sum of the gradient), and
  // its u drifts by that until t1 (reported as before).
  std::vector<double> times = {t1 * (1 - 1e-6)};
  for (double tv : observed_tv) times.push_back(t1 + tv * H * H / c_v);
  std::vector<std::vector<double>>
      rise_rows;                            // per time: the rows' mean rise of u / (gamma_w rise)
  std::vector<double> heights;              // the rows' height above the base / H
  std::map<std::int32_t, double> u_before;  // by particle id
  auto observer = [&](double, const sph::ParticleSet& ps) {
    const double* x0 = ps.data(sph::Field::initial_position);
    const double* u = ps.data(sph::Field::pore_pressure);
    const bool reference = u_before.empty();
    std::map<long, std::array<double, 2>> rows;  // rise sum, count
    for (std::size_t i = 0; i < ps.n_active(); ++i) {
      if (ps.kind()[i] != sph::Kind::fluid) continue;
      const double y0 = x0[2 * i + 1];
      auto& r = rows[std::lround((y0 - base) / col.dp - 0.5)];
      if (reference) {
        u_before[ps.id()[i]] = u[i];
        r[0] += (u[i] - gamma_w * (top - y0)) / (gamma_w * rise);
      } else {
        r[0] += (u[i] - u_before.at(ps.id()[i])) / (gamma_w * rise);
      }
      r[1] += 1;
    }
    std::vector<double> mean;
    heights.clear();
    for (const auto& [row, r] : rows) {
      heights.push_back((row + 0.5) * col.dp / H);
      mean.push_back(r[0] / r[1]);
    }
    rise_rows.push_back(mean);
  };
  std::vector<std::string> overrides = column_overrides(col, times.back() * (1 + 1e-9));
  overrides.insert(overrides.end(), {"sph.soil.drained_surface=false", walls.str()});
  const CaseRun run = run_case(options, col.scene_file, overrides, name, times, observer);
  out.result = level_result(run, level, col.dp);
  // Before t1 the base holds its old head: u moves only by the column's settling.
  for (double r : rise_rows.front()) out.before = std::max(out.before, std::abs(r));
  for (std::size_t k = 1; k < rise_rows.size(); ++k) {
    const double tv = observed_tv[k - 1];
    double mean = 0;
    for (std::size_t r = 0; r < heights.size(); ++r) {
      const double exact = 1 - terzaghi_excess(heights[r], tv);
      out.isochrone_error = std::max(out.isochrone_error, std::abs(rise_rows[k][r] - exact));
      mean += rise_rows[k][r] / double(heights.size());
    }
    out.tv.push_back(tv);
    out.degree.push_back(mean);
    out.degree_exact.push_back(terzaghi_degree(tv));
    out.degree_error = std::max(out.degree_error,
                                std::abs(mean - out.degree_exact.back()) / out.degree_exact.back());
  }
  out.result.error = std::max(out.degree_error, out.isochrone_error);
  out.result.passed = rise_rows.size() == observed_tv.size() + 1 &&
                      out.degree_error <= degree_target && out.isochrone_error <= isochrone_target;
  return out;
}

int verify_head_rise(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  std::vector<LevelResult> levels;
  for (int k = 0; k < options.levels; ++k) {
    const HeadRiseLevel l = run_head_rise_level(options, k);
    levels.push_back(l.result);
    for (std::size_t t = 0; t < l.tv.size(); ++t)
      rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                      l.result.wall_seconds, l.tv[t], l.degree_exact[t], l.degree[t], l.before,
                      l.result.error, l.result.passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  head-rise level " << k << ": dp = " << l.result.dp << " m, " << l.result.particles
      << " particles, " << l.result.steps << " steps, " << l.result.wall_seconds << " s; U error "
      << 100 * l.degree_error << " %, isochrones within " << 100 * l.isochrone_error
      << " % of gamma_w dH; before the rise " << l.before;
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/head-rise.csv",
              {"level", "dp [m]", "particles", "steps", "wall [s]", "T_v", "U exact",
               "U from the rise of u", "largest change before the rise / (gamma_w dH)",
               "error (largest of U and the isochrones)", "passed"},
              rows);
  return levels.back().passed ? 0 : 1;
}

SaturatedColumnLevel run_saturated_column_level(const VerifyOptions& options, int level) {
  const std::string name = "saturated-column-level" + std::to_string(level);
  const Column col = write_column(options, level, name, false);
  const CaseRun run =
      run_case(options, col.scene_file, column_overrides(col, saturated_column_time), name);
  const SettledColumn settled = settled_column(col, run.scene->sph_stage()->particles(0), 0.0);
  SaturatedColumnLevel out;
  out.pore_error = settled.pore_miss / (col.gamma_w * col.H);
  out.stress_error = settled.stress_error;
  out.buoyant_error = settled.buoyant_error;
  out.result = level_result(run, level, col.dp);
  out.result.error = std::max(out.stress_error, out.pore_error);
  out.result.passed = out.stress_error <= saturated_stress_target &&
                      out.pore_error <= saturated_pore_target;
  out.max_speed = run.summary.back()[5];
  return out;
}

PondColumnLevel run_pond_column_level(const VerifyOptions& options, int level) {
  const std::string name = "pond-column-level" + std::to_string(level);
  const Column col = write_column(options, level, name, true);
  auto overrides = column_overrides(col, pond_column_tv * col.H * col.H / col.c_v);
  overrides.push_back(setting("sph.soil.surface_pore_pressure", col.q));
  const CaseRun run = run_case(options, col.scene_file, overrides, name);
  // The total stress carries the pond's weight q; the effective stress does not.
  const SettledColumn settled = settled_column(col, run.scene->sph_stage()->particles(0), col.q);
  PondColumnLevel out;
  out.u0 = col.u0;
  out.u_s = col.q;
  out.pond_error = settled.pore_miss / col.q;
  out.stress_error = settled.stress_error;
  out.result = level_result(run, level, col.dp);
  out.result.error = std::max(out.pond_error, out.stress_error);
  out.result.passed = out.pond_error <= saturated_pore_target &&
                      out.stress_error <= saturated_stress_target;
  return out;
}

FreeWaterColumnLevel run_free_water_column_level(const VerifyOptions& options, int level) {
  const std::string name = "free-water-column-level" + std::to_string(level);
  // The pond as water particles: a block of whole rows over the column, as near the scene's
  // load q as the spacing allows; its weight is the load.
  const Column scene = scene_column(options, level);
  const double dp = scene.dp, g = scene.g, rho_w = scene.rho_w, top = scene.top;
  const double h_w = std::max(1.0, std::round(scene.q / (rho_w * g * dp))) * dp;
  const double q = rho_w * g * h_w;
  const Column col = write_column(options, level, name, true, q);
  auto overrides = column_overrides(col, pond_column_tv * col.H * col.H / col.c_v);
  for (const std::string& o :
       {std::string("sph.soil.surface_pressure=0"),
        "geometry.tank=" + std::to_string(col.x0) + ", 0, " + std::to_string(col.x0 + col.width) +
            ", " + std::to_string(top + h_w + 10 * dp),
        "geometry.fluid=" + std::to_string(col.x0) + ", " + std::to_string(top) + ", " +
            std::to_string(col.x0 + col.width) + ", " + std::to_string(top + h_w),
        std::string("geometry.fluid_materials=water")})
    overrides.push_back(o);
  for (const std::string& o : free_water_settings()) overrides.push_back(o);
  const CaseRun run = run_case(options, col.scene_file, overrides, name);
  const sph::ParticleSet& soil = run.scene->sph_stage()->particles(0);
  FreeWaterColumnLevel out;
  out.u0 = col.u0;
  out.u_s = q;
  out.h_w = h_w;
  // The water at rest: p = rho_w g (top + h_w - y) below its top two layers; its pressure on
  // the soil p_b, the bottom row's mean continued hydrostatically to the soil's top.
  const sph::ParticleSet& water = run.scene->sph_stage()->particles(1);
  const double* xw = water.data(sph::Field::position);
  const double* pw = water.data(sph::Field::pressure);
  double bottom_sum = 0, bottom_count = 0;
  for (std::size_t i = 0; i < water.n_active(); ++i) {
    if (water.kind()[i] != sph::Kind::fluid) continue;
    const double depth = top + h_w - xw[2 * i + 1];
    if (depth > h_w - dp) {
      bottom_sum += pw[i] + rho_w * g * (xw[2 * i + 1] - top);
      bottom_count += 1;
    }
    if (depth >= 2 * dp)
      out.water_error = std::max(out.water_error, std::abs(pw[i] - rho_w * g * depth) / q);
  }
  out.p_bottom = bottom_count > 0 ? bottom_sum / bottom_count : 0.0;
  // The soil: u against the water's pressure p_b and against its weight q; sigma'_v against
  // the buoyant weight -gamma' z, relative to the total vertical stress q + gamma_sat z (the
  // error is one of the total stress, a difference of two stresses of the size of q, as in the
  // water-on-soil case) and, as in the pond column, to gamma_sat z alone.
  const double* x = soil.data(sph::Field::position);
  const double* st = soil.data(sph::Field::stress);
  const double* u = soil.data(sph::Field::pore_pressure);
  for (std::size_t i = 0; i < soil.n_active(); ++i) {
    if (soil.kind()[i] != sph::Kind::fluid) continue;
    const double depth = top - x[2 * i + 1];
    const double excess = u[i] - col.gamma_w * depth;
    out.pond_error = std::max(out.pond_error, std::abs(excess - q) / q);
    out.own_pond_error =
        std::max(out.own_pond_error, std::abs(excess - out.p_bottom) / out.p_bottom);
    if (depth < 3 * dp) continue;
    const double miss = std::abs(st[6 * i + 1] + u[i] + (col.rho - col.rho_w) * col.g * depth);
    out.stress_error = std::max(out.stress_error, miss / (q + col.rho * col.g * depth));
    out.plain_stress_error = std::max(out.plain_stress_error, miss / (col.rho * col.g * depth));
  }
  const nlohmann::json report = run.scene->sph_stage()->module(0).report();
  out.wet_surface =
      report.value("drained surface particles under free water, at its pressure (last step)", 0L);
  out.result = level_result(run, level, dp);
  out.result.error = std::max({out.own_pond_error, out.stress_error, out.water_error});
  out.result.passed =
      out.own_pond_error <= saturated_pore_target && out.pond_error <= free_water_target &&
      out.stress_error <= saturated_stress_target && out.water_error <= free_water_target;
  return out;
}

int verify_free_water_column(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  bool passed = false;
  for (int k = 0; k < options.levels; ++k) {
    const FreeWaterColumnLevel l = run_free_water_column_level(options, k);
    passed = l.result.passed;
    rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                    l.result.wall_seconds, l.result.error, l.own_pond_error, l.pond_error,
                    l.stress_error, l.plain_stress_error, l.water_error, l.u0, l.u_s, l.p_bottom,
                    l.h_w, double(l.wet_surface), l.result.passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  free-water-column level " << k << ": dp = " << l.result.dp << " m, "
      << l.result.particles << " particles, " << l.result.steps << " steps, "
      << l.result.wall_seconds << " s; " << l.h_w << " m of water (weight " << l.u_s
      << " Pa, pressure on the soil " << l.p_bottom << " Pa); the excess pore pressure from "
      << l.u0 << " Pa to the water's pressure within " << 100 * l.own_pond_error
      << " % at every depth (to its weight within " << 100 * l.pond_error << " %), sigma'_v within "
      << 100 * l.stress_error << " % of the total vertical stress below the top three layers ("
      << 100 * l.plain_stress_error << " % of gamma_sat z), the water hydrostatic within "
      << 100 * l.water_error << " % of its weight; " << l.wet_surface
      << " surface particles drained at the water's "
      << "pressure";
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/free-water-column.csv",
              {"level", "dp [m]", "particles", "steps", "wall [s]", "error (the largest)",
               "max |u - gamma_w z - p_b| / p_b (p_b the water's pressure on the soil)",
               "max |u - gamma_w z - q| / q (q = rho_w g h_w, the water's weight)",
               "max |sigma'_v + gamma' z| / (q + gamma_sat z) (z >= 3 dp)",
               "max |sigma'_v + gamma' z| / (gamma_sat z) (z >= 3 dp)",
               "max |p - rho_w g d| / q (water, d >= 2 dp)", "u0 [Pa]", "q [Pa]", "p_b [Pa]",
               "h_w [m]", "surface particles under water", "passed"},
              rows);
  return passed ? 0 : 1;
}

SubmergedSlopeLevel run_submerged_slope_level(const VerifyOptions& options, int level) {
  const std::string name = "submerged-slope-level" + std::to_string(level);
  // A consolidating soil 1 m long whose surface falls from 0.6 m to 0.3 m, under still water
  // to z_w = 1 m, between impermeable free-slip walls: the water's depth over the surface, and
  // with it the pressure the drained surface takes, varies from 0.4 to 0.7 m of head. The soil
  // starts from the K0 state of its buoyant weight with the hydrostatic u = gamma_w (z_w - y)
  // (written as a particle file); the K0 state of a slope is not in equilibrium, so the soil
  // deforms and the excess it makes drains. Settled: u = gamma_w (z_w - y) everywhere (one
  // head z_w through the soil and the water).
  const Column c = scene_column(options, level);
  const double dp = c.dp, g = c.g, rho = c.rho, rho_w = c.rho_w, k0 = c.k0, gamma_w = c.gamma_w;
  const double L = 1.0, y_left = 0.6, y_right = 0.3, z_w = 1.0;
  const std::string& scene_file = c.scene_file;
  auto surface = [&](double x) { return y_left + (y_right - y_left) * x / L; };
  const std::string file = options.output_dir + "/runs/" + name + "-slope.h5";
  std::filesystem::create_directories(options.output_dir + "/runs");
  std::vector<double> x, stress, u;
  const long nx = std::lround(L / dp), ny = std::lround(y_left / dp);
  for (long i = 0; i < nx; ++i)
    for (long j = 0; j < ny; ++j) {
      const double xi = (i + 0.5) * dp, yj = (j + 0.5) * dp;
      if (yj >= surface(xi) - 1e-9) continue;  // the water polygon holds the points above
      x.push_back(xi);
      x.push_back(yj);
      const double sv = -(rho - rho_w) * g * (surface(xi) - yj);
      for (double v : {k0 * sv, sv, k0 * sv, 0.0, 0.0, 0.0}) stress.push_back(v);
      u.push_back(gamma_w * (z_w - yj));
    }
  {
    core::Hdf5Writer w(file);
    w.write("position", x);
    w.write("stress", stress);
    w.write("pore_pressure", u);
    w.close();
  }
  // Three times the drainage time of the deepest column.
  const double end = 3.0 * y_left * y_left / c.c_v;
  std::ostringstream water;
  water << "geometry.fluid_polygons=0, " << y_left << ", " << L << ", " << y_right << ", " << L
        << ", " << z_w << ", 0, " << z_w << ", 0, " << y_left;
  std::vector<std::string> overrides = {
      setting("sph.dp", dp),
      "geometry.fluid=",
      "geometry.particle_file=" + file,
      "sph.soil.initial_stress=file",
      "sph.soil.surface_pressure=0",
      setting("sph.end_time", end),
      "geometry.tank=0, 0, " + std::to_string(L) + ", " + std::to_string(z_w + 10 * dp),
      water.str(),
      "geometry.polygon_materials=water"};
  for (const std::string& o : free_water_settings()) overrides.push_back(o);
  const CaseRun run = run_case(options, scene_file, overrides, name);
  const sph::ParticleSet& soil = run.scene->sph_stage()->particles(0);
  const double* xs = soil.data(sph::Field::position);
  const double* us = soil.data(sph::Field::pore_pressure);
  SubmergedSlopeLevel out;
  for (std::size_t i = 0; i < soil.n_active(); ++i) {
    if (soil.kind()[i] != sph::Kind::fluid) continue;
    const double head = us[i] / gamma_w + xs[2 * i + 1];
    out.head_error = std::max(out.head_error, std::abs(head - z_w) / z_w);
  }
  const nlohmann::json report = run.scene->sph_stage()->module(0).report();
  out.wet_surface =
      report.value("drained surface particles under free water, at its pressure (last step)", 0L);
  out.end_time = end;
  out.result = level_result(run, level, dp);
  out.result.error = out.head_error;
  out.result.passed = out.head_error <= saturated_pore_target;
  return out;
}

int verify_submerged_slope(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  bool passed = false;
  for (int k = 0; k < options.levels; ++k) {
    const SubmergedSlopeLevel l = run_submerged_slope_level(options, k);
    passed = l.result.passed;
    rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                    l.result.wall_seconds, l.head_error, double(l.wet_surface),
                    l.result.passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  submerged-slope level " << k << ": dp = " << l.result.dp << " m, " << l.result.particles
      << " particles, " << l.result.steps << " steps, " << l.result.wall_seconds
      << " s to t = " << l.end_time << " s; the head u / gamma_w + y "
      << "within " << 100 * l.head_error << " % of the water's level z_w at every soil "
      << "particle; " << l.wet_surface << " surface particles drained at the water's pressure";
    core::Log::info(m.str());
  }
  write_table(
      options.output_dir + "/submerged-slope.csv",
      {"level", "dp [m]", "particles", "steps", "wall [s]",
       "error: max |u / gamma_w + y - z_w| / z_w", "surface particles under water", "passed"},
      rows);
  return passed ? 0 : 1;
}

int verify_pond_column(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  bool passed = false;
  for (int k = 0; k < options.levels; ++k) {
    const PondColumnLevel l = run_pond_column_level(options, k);
    passed = l.result.passed;
    rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                    l.result.wall_seconds, l.result.error, l.pond_error, l.stress_error, l.u0,
                    l.u_s, l.result.passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  pond-column level " << k << ": dp = " << l.result.dp << " m, " << l.result.particles
      << " particles, " << l.result.steps << " steps, " << l.result.wall_seconds
      << " s; the excess pore pressure from " << l.u0 << " Pa to the pond's " << l.u_s
      << " Pa within " << 100 * l.pond_error << " % at every depth, sigma'_v within "
      << 100 * l.stress_error << " % of gamma_sat z of the buoyant weight below the top three "
      << "layers";
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/pond-column.csv",
              {"level", "dp [m]", "particles", "steps", "wall [s]", "error (the larger)",
               "max |u - gamma_w z - u_s| / u_s",
               "max |sigma'_v - gamma' z| / (gamma_sat z) (z >= 3 dp)", "u0 [Pa]", "u_s [Pa]",
               "passed"},
              rows);
  return passed ? 0 : 1;
}

int verify_saturated_column(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  bool passed = false;
  for (int k = 0; k < options.levels; ++k) {
    const SaturatedColumnLevel l = run_saturated_column_level(options, k);
    passed = l.result.passed;
    rows.push_back({double(k), l.result.dp, double(l.result.particles), double(l.result.steps),
                    l.result.wall_seconds, l.result.error, l.stress_error, l.buoyant_error,
                    l.pore_error,
                    l.max_speed, l.result.passed ? 1.0 : 0.0});
    std::ostringstream m;
    m << "  saturated-column level " << k << ": dp = " << l.result.dp << " m, "
      << l.result.particles << " particles, " << l.result.steps << " steps, "
      << l.result.wall_seconds << " s; sigma'_v within " << 100 * l.stress_error
      << " % of gamma_sat z (" << 100 * l.buoyant_error
      << " % of gamma' z) below the top three layers, u within " << 100 * l.pore_error
      << " % of gamma_w H of hydrostatic, max speed " << l.max_speed << " m/s";
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/saturated-column.csv",
              {"level", "dp [m]", "particles", "steps", "wall [s]", "error (the larger)",
               "max |sigma'_v - gamma' z| / (gamma_sat z) (z >= 3 dp)",
               "max |sigma'_v - gamma' z| / (gamma' z) (z >= 3 dp)",
               "max |u - gamma_w z| / (gamma_w H)", "max speed at end [m/s]", "passed"},
              rows);
  return passed ? 0 : 1;
}

int verify_terzaghi(const VerifyOptions& options) {
  std::vector<std::vector<double>> rows;
  bool passed = false;
  for (int k = 0; k < options.levels; ++k) {
    const TerzaghiLevel l = run_terzaghi_level(options, k);
    passed = l.result.passed;
    for (std::size_t t = 0; t < l.tv.size(); ++t) {
      std::vector<double> row = {double(k), l.result.dp, double(l.result.particles),
                                 double(l.result.steps), l.result.wall_seconds, l.tv[t],
                                 l.u_exact[t], l.u_pore[t], l.u_settlement[t]};
      for (std::size_t c = 0; c < isochrone_depths.size(); ++c) {
        row.push_back(l.isochrone[t][c]);
        row.push_back(terzaghi_excess(isochrone_depths[c], l.tv[t]));
      }
      row.insert(row.end(), {l.dt, l.flow_substeps, l.flow_substeps_max, l.result.error,
                             l.result.passed ? 1.0 : 0.0});
      rows.push_back(row);
    }
    std::ostringstream m;
    m << "  terzaghi level " << k << ": dp = " << l.result.dp << " m, " << l.result.particles
      << " particles, " << l.result.steps << " steps (dt " << l.dt << " s, flow sub-steps "
      << l.flow_substeps << " mean, " << l.flow_substeps_max << " most), "
      << l.result.wall_seconds << " s; U error " << 100 * l.degree_error
      << " % (pore pressure), " << 100 * l.settlement_error
      << " % (settlement); isochrones within " << 100 * l.isochrone_error << " % of u0";
    core::Log::info(m.str());
  }
  write_table(options.output_dir + "/terzaghi.csv",
              {"level", "dp [m]", "particles", "steps", "wall [s]", "T_v", "U exact",
               "U from u_e", "U from settlement", "u_e/u0 z/H=0.25", "series 0.25",
               "u_e/u0 z/H=0.5", "series 0.5", "u_e/u0 z/H=0.75", "series 0.75",
               "u_e/u0 z/H=1", "series 1", "dt [s]", "flow sub-steps mean",
               "flow sub-steps most", "error (largest of the three)", "passed"},
              rows);
  return passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
