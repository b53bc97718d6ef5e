#include "sph/runout.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

namespace geohazard::sph {

namespace {
constexpr double none = std::numeric_limits<double>::quiet_NaN();
}

Runout::Runout(double x_lower, double x_upper, double dp, int thickness)
    : x0_(x_lower),
      dp_(dp),
      n_(static_cast<std::size_t>((x_upper - x_lower) / dp) + 2),
      thickness_(thickness) {}

bool Runout::applies(const std::vector<const ParticleSet*>& sets) {
  for (const ParticleSet* s : sets)
    if (s->has(Field::initial_position)) return true;
  return false;
}

std::size_t Runout::column(double x) const {
  const double c = std::floor((x - x0_) / dp_);
  return static_cast<std::size_t>(std::clamp(c, 0.0, double(n_ - 1)));
}

Runout::Columns Runout::bin(const std::vector<const ParticleSet*>& sets, bool initial) const {
  Columns c;
  c.count.assign(n_, 0);
  c.top.assign(n_, -1e300);
  c.bottom.assign(n_, 1e300);
  c.front.assign(n_, -1e300);
  c.rear.assign(n_, 1e300);
  c.volume.assign(n_, 0);
  for (const ParticleSet* s : sets) {
    if (initial && !s->has(Field::initial_position)) continue;
    const int dim = s->dim();
    const double* x = s->data(initial ? Field::initial_position : Field::position);
    const double* m = s->data(Field::mass);
    const double* rho = s->data(Field::density);
    for (std::size_t i = 0; i < s->n_active(); ++i) {
      if (s->kind()[i] != Kind::fluid) continue;
      const double xi = x[dim * i], zi = x[dim * i + dim - 1];
      const std::size_t k = column(xi);
      ++c.count[k];
      c.top[k] = std::max(c.top[k], zi);
      c.bottom[k] = std::min(c.bottom[k], zi);
      c.front[k] = std::max(c.front[k], xi);
      c.rear[k] = std::min(c.rear[k], xi);
      c.volume[k] += m[i] / rho[i];
    }
  }
  return c;
}

double Runout::deposit_front(const Columns& c) const {
  for (std::size_t k = n_; k-- > 0;)
    if (c.count[k] >= static_cast<std::size_t>(thickness_)) return c.front[k];
  return none;
}

double Runout::deposit_rear(const Columns& c) const {
  for (std::size_t k = 0; k < n_; ++k)
    if (c.count[k] >= static_cast<std::size_t>(thickness_)) return c.rear[k];
  return none;
}

double Runout::deposit_front(const std::vector<const ParticleSet*>& sets) const {
  return deposit_front(bin(sets, false));
}

RunoutMeasures Runout::measure(const std::vector<const ParticleSet*>& sets) const {
  std::vector<const ParticleSet*> carrying;
  for (const ParticleSet* s : sets)
    if (s->has(Field::initial_position)) carrying.push_back(s);
  const Columns before = bin(carrying, true), now = bin(carrying, false);
  RunoutMeasures r;
  r.rear = deposit_rear(now);
  r.runout_plus = deposit_front(now) - deposit_front(before);
  r.runout_minus = deposit_rear(before) - r.rear;
  for (const ParticleSet* s : carrying) {
    const int dim = s->dim();
    const double* x = s->data(Field::position);
    const double* x0 = s->data(Field::initial_position);
    const double* m = s->data(Field::mass);
    const double* rho = s->data(Field::density);
    for (std::size_t i = 0; i < s->n_active(); ++i) {
      if (s->kind()[i] != Kind::fluid) continue;
      r.mass += m[i];
      double u2 = 0;
      for (int d = 0; d < dim; ++d) u2 += (x[dim * i + d] - x0[dim * i + d]) * (x[dim * i + d] - x0[dim * i + d]);
      if (u2 > dp_ * dp_) r.moved_volume += m[i] / rho[i];
      const std::size_t k = column(x[dim * i]);
      const double z = x[dim * i + dim - 1];
      if (before.count[k] == 0 || z > before.top[k] + 0.5 * dp_ || z < before.bottom[k] - 0.5 * dp_)
        r.mass_outside += m[i];
    }
  }
  return r;
}

std::string Runout::deposit_profile_csv(const std::vector<const ParticleSet*>& sets) const {
  std::vector<const ParticleSet*> carrying;
  for (const ParticleSet* s : sets)
    if (s->has(Field::initial_position)) carrying.push_back(s);
  const Columns before = bin(carrying, true), now = bin(carrying, false);
  std::vector<double> ground(n_, -1e300);
  for (const ParticleSet* s : sets) {
    const int dim = s->dim();
    const double* x = s->data(Field::position);
    for (std::size_t i = 0; i < s->n_active(); ++i)
      if (s->kind()[i] == Kind::wall) {
        const std::size_t k = column(x[dim * i]);
        ground[k] = std::max(ground[k], x[dim * i + dim - 1]);
      }
  }
  std::size_t first = n_, last = 0;
  for (std::size_t k = 0; k < n_; ++k)
    if (before.count[k] + now.count[k] > 0) first = std::min(first, k), last = k;
  std::ostringstream out;
  out.precision(10);
  out << "x [m],ground [m],surface before [m],surface after [m],thickness before [m],"
         "thickness after [m]\n";
  auto value = [&](bool present, double v) {
    if (present) out << v;
  };
  for (std::size_t k = first; k <= last && first < n_; ++k) {
    out << x0_ + (double(k) + 0.5) * dp_ << ',';
    value(ground[k] > -1e299, ground[k] + 0.5 * dp_);
    out << ',';
    value(before.count[k] > 0, before.top[k] + 0.5 * dp_);
    out << ',';
    value(now.count[k] > 0, now.top[k] + 0.5 * dp_);
    out << ',' << before.volume[k] / dp_ << ',' << now.volume[k] / dp_ << '\n';
  }
  return out.str();
}

}  // namespace geohazard::sph
