#include "coupling/at_rest.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <sstream>
#include <vector>

#include "core/parameters.h"
#include "sph/sph_stage.h"

namespace geohazard::coupling {

nlohmann::ordered_json AtRestResult::record() const {
  return {{"settling time [s]", time},
          {"largest stress drift / |sigma_v| (below 3 dp)", stress_drift},
          {"median stress drift / |sigma_v| (below 3 dp)", median_drift},
          {"at particle", particle},
          {"its position [m]", {x, y}},
          {"largest effective stress drift / |sigma'_v| (below 3 dp)", effective_drift},
          {"largest speed / sqrt(g H)", speed_ratio},
          {"largest water speed / sqrt(g H)", water_speed_ratio},
          {"largest displacement [m]", max_displacement}};
}

namespace {
/// sqrt(g H), H the height of the seeded body (plus one spacing) [m/s].
double speed_scale(const SeededParticles& seeded, double dp, double g) {
  double bottom = 1e300, highest = -1e300;
  for (std::size_t p = 0; p < seeded.size(); ++p) {
    bottom = std::min(bottom, seeded.position[2 * p + 1]);
    highest = std::max(highest, seeded.position[2 * p + 1]);
  }
  return std::sqrt(g * std::max(highest - bottom + dp, dp));
}
}  // namespace

AtRestResult measure_at_rest(const SeededParticles& seeded, const sph::ParticleSet& ps, double dp,
                             double g) {
  // Depth below the top of each column of width dp, for the particles the criterion keeps.
  std::map<long, double> top;
  for (std::size_t p = 0; p < seeded.size(); ++p) {
    const long col = std::lround(seeded.position[2 * p] / dp - 0.5);
    const double y = seeded.position[2 * p + 1];
    top[col] = top.count(col) ? std::max(top[col], y) : y;
  }
  AtRestResult out;
  std::vector<double> drifts;
  const double* x = ps.data(sph::Field::position);
  const double* v = ps.data(sph::Field::velocity);
  const double* s = ps.data(sph::Field::stress);
  // The mapped stress is effective; a soil that carries pore pressure holds the total stress.
  const double* u = ps.has(sph::Field::pore_pressure) ? ps.data(sph::Field::pore_pressure) : nullptr;
  const double scale = speed_scale(seeded, dp, g);
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    const std::size_t p = static_cast<std::size_t>(ps.id()[i]);
    const double x0 = seeded.position[2 * p], y0 = seeded.position[2 * p + 1];
    out.speed_ratio = std::max(out.speed_ratio, std::hypot(v[2 * i], v[2 * i + 1]) / scale);
    out.max_displacement = std::max(out.max_displacement, std::hypot(x[2 * i] - x0, x[2 * i + 1] - y0));
    if (top.at(std::lround(x0 / dp - 0.5)) - y0 < 3 * dp * (1 - 1e-9)) continue;
    const double u0 = seeded.pore_pressure.empty() ? 0.0 : seeded.pore_pressure[p];
    const double sv = std::abs(seeded.stress[6 * p + 1] - u0);
    const double sv_eff = std::abs(seeded.stress[6 * p + 1]);
    if (!(sv > 0)) continue;
    double own = 0;
    for (int k = 0; k < 4; ++k) {
      const double effective = s[6 * i + k] + (u && k < 3 ? u[i] : 0.0);
      const double change = std::abs(effective - seeded.stress[6 * p + k]);
      const double drift = change / sv;
      if (sv_eff > 0) out.effective_drift = std::max(out.effective_drift, change / sv_eff);
      own = std::max(own, drift);
      if (drift > out.stress_drift) {
        out.stress_drift = drift;
        out.particle = static_cast<long>(p);
        out.x = x0;
        out.y = y0;
      }
    }
    drifts.push_back(own);
  }
  if (!drifts.empty()) {
    std::nth_element(drifts.begin(), drifts.begin() + drifts.size() / 2, drifts.end());
    out.median_drift = drifts[drifts.size() / 2];
  }
  return out;
}

double water_speed_ratio(const SeededParticles& seeded, const sph::ParticleSet& ps, double dp,
                         double g) {
  const double scale = speed_scale(seeded, dp, g);
  const double* v = ps.data(sph::Field::velocity);
  double out = 0;
  for (std::size_t i = 0; i < ps.n_active(); ++i)
    if (ps.kind()[i] == sph::Kind::fluid)
      out = std::max(out, std::hypot(v[2 * i], v[2 * i + 1]) / scale);
  return out;
}

AtRestResult check_at_rest(const core::Parameters& scene, const SeededParticles& seeded,
                           const std::string& output_dir, double time, double damping) {
  core::Parameters prm = scene;
  std::ostringstream t, c;
  t.precision(17);
  t << time;
  prm.set("sph.end_time", t.str());
  prm.set("sph.max_steps", "0");
  prm.set("sph.soil.strength_factor", "1");
  prm.set("sph.soil.residual_zone", "none");
  prm.set("sph.soil.pore_pressure_trigger", "false");
  // The check settles for its whole time: the runout's stop at a small share of the peak
  // kinetic energy would end it as soon as the first transient has rung down.
  prm.set("sph.stop_kinetic_fraction", "0");
  if (damping > 0) {
    c.precision(17);
    c << damping;
    prm.set("sph.soil.viscous_damping", c.str());
  }
  prm.set("output.checkpoint_steps", "0");
  prm.set("output.checkpoint_wall_seconds", "0");
  sph::SphStage stage(prm);
  std::filesystem::create_directories(output_dir);
  stage.set_progress(false);
  stage.run(output_dir);

  AtRestResult out = measure_at_rest(seeded, stage.particles(), prm.real("sph.dp"),
                                     prm.real("sph.gravity"));
  for (std::size_t k = 1; k < stage.n_bodies(); ++k)
    if (stage.body_name(k) == "water")
      out.water_speed_ratio = water_speed_ratio(seeded, stage.particles(k), prm.real("sph.dp"),
                                                prm.real("sph.gravity"));
  out.time = time;
  return out;
}

}  // namespace geohazard::coupling
