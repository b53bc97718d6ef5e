// The SPH soil module's unsaturated pore water (a material with sph.soil.retention): Bishop's
// effective stress, the water content the flow advances, and the walls drained at a head.
//
// Water content: theta(u) = n S(psi) + u / K_f, psi = u / gamma_w, per unit volume of the
// mixture. Its balance over a particle with incompressible grains (n dS + S n du / K_w =
// -S tr D dt - div q dt, K_f = K_w / n as sph.soil.pore_fluid_bulk_modulus means it) is
// d theta = -S tr D dt + div(k k_rel / gamma_w grad phi) dt, with the pore water's
// compressibility counted as in the saturated mixture: theta is then strictly increasing in u,
// at least 1 / K_f per Pa, so every theta has one u (saturated: u = K_f (theta - n)).
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/error.h"
#include "core/parameters.h"
#include "sph/soil.h"
#include "sph/wall_image.h"

namespace geohazard::sph {

double SoilModule::bishop_chi(const SoilMaterial& m, double u) const {
  return m.unsaturated && u < 0 ? m.retention.saturation(u / gamma_w_) : 1.0;
}

double SoilModule::water_content(const SoilMaterial& m, double u) const {
  return m.porosity * m.retention.saturation(u / gamma_w_) + u / k_f_;
}

double SoilModule::water_capacity(const SoilMaterial& m, double u) const {
  return m.porosity * m.retention.capacity(u / gamma_w_) / gamma_w_ + 1.0 / k_f_;
}

double SoilModule::pore_pressure_at(const SoilMaterial& m, double theta, double guess) const {
  const double n = m.porosity;
  if (theta >= n) return k_f_ * (theta - n);  // saturated: S = 1
  // theta < theta(0) = n: a suction. Bracket [lo, 0] with theta(lo) <= theta, widened from
  // the guess; theta(u) >= n S_res + u / K_f bounds how far.
  double hi = 0, lo = std::min(guess, -gamma_w_ * 1e-6);
  while (water_content(m, lo) > theta) {
    hi = lo;
    lo *= 4;
  }
  double u = std::clamp(guess, lo, hi);
  const double tolerance = 1e-13 * std::max(1.0, std::abs(theta));
  for (int it = 0; it < 100; ++it) {
    const double f = water_content(m, u) - theta;
    if (std::abs(f) <= tolerance) return u;
    (f > 0 ? hi : lo) = u;
    const double step = f / water_capacity(m, u);
    double next = u - step;
    // Newton's step where it stays inside the bracket, bisection otherwise.
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    if (next == u || hi - lo <= 1e-15 * std::max(1.0, std::abs(lo))) return next;
    u = next;
  }
  return u;
}

void SoilModule::read_drained_walls(const core::Parameters& prm) {
  const std::string key = "sph.soil.drained_walls";
  drained_walls_ = read_wall_boxes(prm, key, env_.dim, {"head"}, "H", "the total head [m]");
  if (!drained_walls_.empty() && pore_ != PorePressure::consolidating &&
      prm.text("sph.soil.pore_pressure") != "consolidating")
    throw core::InputError(prm.source_file(), key,
                           "a drained wall takes the flow of the pore water: it needs "
                           "pore_pressure = consolidating");
}

void SoilModule::set_time(double t) {
  for (auto& w : drained_walls_) w.set_time(t);
}

void SoilModule::check_particles(const ParticleSet& ps) const {
  check_wall_boxes_hold_walls(drained_walls_, ps, source_file_, "sph.soil.drained_walls",
                              "would drain nothing");
}

int SoilModule::drained_wall_box(const double* b) const {
  const int D = env_.dim;
  for (std::size_t k = 0; k < drained_walls_.size(); ++k)
    if (drained_walls_[k].holds(b, D)) return static_cast<int>(k);
  return -1;
}

}  // namespace geohazard::sph
