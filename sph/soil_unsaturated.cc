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
  const std::string text = prm.text(key);
  const int D = env_.dim;
  std::stringstream entries(text);
  std::string entry;
  while (std::getline(entries, entry, ';')) {
    if (entry.find_first_not_of(" \t") == std::string::npos) continue;
    const std::size_t colon = entry.find(':');
    auto fail = [&](const std::string& why) {
      throw core::InputError(prm.source_file(), key, "entry '" + entry + "': " + why);
    };
    if (colon == std::string::npos) fail("expected 'x0, y0, x1, y1: head H'");
    std::vector<double> box;
    {
      std::stringstream coords(entry.substr(0, colon));
      std::string c;
      while (std::getline(coords, c, ',')) {
        std::size_t used = 0;
        double v = 0;
        try {
          v = std::stod(c, &used);
        } catch (const std::exception&) {
          fail("'" + c + "' is not a number");
        }
        if (c.find_first_not_of(" \t", used) != std::string::npos)
          fail("'" + c + "' is not a number");
        box.push_back(v);
      }
    }
    if (static_cast<int>(box.size()) != 2 * D)
      fail("a box needs " + std::to_string(2 * D) + " coordinates in " + std::to_string(D) +
           "D (x0, y0" + (D == 3 ? std::string(", z0") : std::string()) + ", x1, y1" +
           (D == 3 ? std::string(", z1") : std::string()) + ")");
    std::stringstream rest(entry.substr(colon + 1));
    std::string word, tail;
    double head = 0;
    if (!(rest >> word) || word != "head" || !(rest >> head) || (rest >> tail))
      fail("expected ': head H' with the total head H [m]");
    if (!std::isfinite(head)) fail("the head must be finite");
    DrainedWall w{};
    for (int d = 0; d < D; ++d) {
      w.lo[d] = std::min(box[d], box[D + d]);
      w.hi[d] = std::max(box[d], box[D + d]);
    }
    w.head = head;
    drained_walls_.push_back(w);
  }
  if (!drained_walls_.empty() && pore_ != PorePressure::consolidating &&
      prm.text("sph.soil.pore_pressure") != "consolidating")
    throw core::InputError(prm.source_file(), key,
                           "a drained wall takes the flow of the pore water: it needs "
                           "pore_pressure = consolidating");
}

void SoilModule::check_particles(const ParticleSet& ps) const {
  if (drained_walls_.empty()) return;
  const int D = env_.dim;
  const double* x = ps.data(Field::position);
  const double* image = ps.has(Field::wall_image) ? ps.data(Field::wall_image) : nullptr;
  for (std::size_t k = 0; k < drained_walls_.size(); ++k) {
    const DrainedWall& w = drained_walls_[k];
    std::size_t held = 0;
    for (std::size_t i = 0; image && i < ps.size(); ++i) {
      if (ps.kind()[i] != Kind::wall) continue;
      double b[3] = {};
      wall_surface_point(x, image, i, D, b);
      held += w.holds(b, D) ? 1 : 0;
    }
    if (held == 0) {
      std::ostringstream m;
      m << "box " << k + 1 << " (";
      for (int d = 0; d < D; ++d) m << (d ? ", " : "") << w.lo[d];
      for (int d = 0; d < D; ++d) m << ", " << w.hi[d];
      m << ": head " << w.head
        << ") holds the wall surface of no wall particle: it would drain nothing (the wall "
           "surface lies midway between a wall particle and its mirror image)";
      throw core::InputError(source_file_, "sph.soil.drained_walls", m.str());
    }
  }
}

int SoilModule::drained_wall_box(const double* b) const {
  const int D = env_.dim;
  for (std::size_t k = 0; k < drained_walls_.size(); ++k)
    if (drained_walls_[k].holds(b, D)) return static_cast<int>(k);
  return -1;
}

}  // namespace geohazard::sph
