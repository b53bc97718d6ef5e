#include "sph/interaction_water_soil.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>

#include "core/log.h"
#include "sph/soil.h"
#include "sph/water.h"

namespace geohazard::sph {

WaterSoilInteraction::WaterSoilInteraction(const WaterModule& water, SoilModule& soil,
                                           const Environment& env)
    : water_(water), soil_(soil), env_(env) {}

void WaterSoilInteraction::initialize(ParticleSet& water, ParticleSet& soil) {
  if (soil_.takes_free_water())
    core::Log::info(
        "water:soil: the consolidating soil's drained surface takes the water's own pressure "
        "where the water stands over it (and sph.soil.surface_pore_pressure elsewhere)");
  // The weight of the water above a soil particle is a surcharge on its K0 stress: sigma_v
  // gains -g (water mass above in its column of width dp) / dp^(dim-1), the horizontal
  // stresses K0 times that (a laterally confined layer under a uniform load).
  if (soil_.initial_stress() != SoilModule::InitialStress::k0) return;
  const int dim = soil.dim(), up = dim - 1;
  const double dp = env_.dp, g = -env_.gravity[up];
  const double area = std::pow(dp, dim - 1);
  const double* xs = soil.data(Field::position);
  const double* xw = water.data(Field::position);
  const double* mw = water.data(Field::mass);
  double lo[2] = {1e300, 1e300};
  for (std::size_t j = 0; j < soil.size(); ++j)
    if (soil.kind()[j] == Kind::fluid)
      for (int d = 0; d < up; ++d) lo[d] = std::min(lo[d], xs[dim * j + d]);
  if (!(lo[0] < 1e300)) return;
  auto column = [&](const double* x) {
    std::array<long, 2> c{{0, 0}};
    for (int d = 0; d < up; ++d) c[d] = std::lround((x[d] - lo[d]) / dp);
    return c;
  };
  // Per column the water particles by height, with the mass at and above each.
  std::map<std::array<long, 2>, std::vector<std::pair<double, double>>> columns;
  for (std::size_t i = 0; i < water.size(); ++i)
    if (water.kind()[i] == Kind::fluid)
      columns[column(xw + dim * i)].emplace_back(xw[dim * i + up], mw[i]);
  for (auto& [c, list] : columns) {
    std::sort(list.begin(), list.end());
    for (std::size_t k = list.size() - 1; k-- > 0;) list[k].second += list[k + 1].second;
  }
  double* s = soil.data(Field::stress);
  double* p = soil.data(Field::pressure);
  const auto& table = soil_.materials();
  for (std::size_t j = 0; j < soil.size(); ++j) {
    if (soil.kind()[j] != Kind::fluid) continue;
    const auto it = columns.find(column(xs + dim * j));
    if (it == columns.end()) continue;
    const auto& list = it->second;
    const double z = xs[dim * j + up];
    const auto above = std::upper_bound(list.begin(), list.end(), std::make_pair(z, 1e300));
    if (above == list.end()) continue;
    const double dsv = -g * above->second / area;  // tension positive
    const double k0 = table[soil.material()[j]].k0;
    for (int c = 0; c < 3; ++c) s[6 * j + c] += (c == up ? 1.0 : k0) * dsv;
    p[j] = -(s[6 * j] + s[6 * j + 1] + s[6 * j + 2]) / 3.0;
  }
}

void WaterSoilInteraction::configuration_rates(ParticleSet& water, ParticleSet& soil,
                                               const CrossLists& lists) {
  // A consolidating soil drains under the water at the water's pressure: its pore flow, in the
  // soil's update_configuration that follows, reads it at this step's positions.
  if (soil_.takes_free_water())
    with_kernel(env_, [&](const auto& k) {
      extrapolate(water, soil, lists.ba, k, soil_.free_water_pressure(), &soil_.under_free_water());
    });
  // The soil as a moving boundary in the water's continuity: rho_i V_j v_ij . grad_i W_ij.
  with_kernel(env_, [&](const auto& kernel) {
    constexpr int D = std::decay_t<decltype(kernel)>::dimension;
    const std::size_t n = water.n_active();
    const double* x = water.data(Field::position);
    const double* v = water.data(Field::velocity);
    const double* rho = water.data(Field::density);
    double* drho = water.data(Field::density_rate);
    const std::int32_t* kind = water.kind();
    const double* xs = soil.data(Field::position);
    const double* vs = soil.data(Field::velocity);
    const double* ms = soil.data(Field::mass);
    const double* rhos = soil.data(Field::density);
#pragma omp parallel for schedule(dynamic, 256)
    for (std::size_t i = 0; i < n; ++i) {
      if (kind[i] != Kind::fluid || lists.ab.size(i) == 0) continue;
      double div = 0;
      for (const std::uint32_t* it = lists.ab.begin(i); it != lists.ab.end(i); ++it) {
        const std::uint32_t j = *it;
        double dx[3] = {0, 0, 0}, r2 = 0, vx = 0;
        for (int d = 0; d < D; ++d) {
          dx[d] = x[D * i + d] - xs[D * j + d];
          r2 += dx[d] * dx[d];
        }
        for (int d = 0; d < D; ++d) vx += (v[D * i + d] - vs[D * j + d]) * dx[d];
        div += vx * ms[j] / rhos[j] * kernel.gradient_factor(std::sqrt(r2));
      }
      drho[i] += rho[i] * div;
    }
  });
}

template <class K>
void WaterSoilInteraction::extrapolate(const ParticleSet& water, const ParticleSet& soil,
                                       const NeighbourList& ba, const K& kernel,
                                       std::vector<double>& p_out,
                                       std::vector<unsigned char>* has) const {
  constexpr int D = K::dimension;
  const std::size_t n = soil.n_active();
  p_out.assign(n, 0.0);
  if (has) has->assign(n, 0);
  double* pj = p_out.data();
  unsigned char* on = has ? has->data() : nullptr;
  const double* xs = soil.data(Field::position);
  const double* x = water.data(Field::position);
  const double* p = water.data(Field::pressure);
  const double* rho = water.data(Field::density);
  const std::int32_t* kind = soil.kind();
  const auto& g = env_.gravity;
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t j = 0; j < n; ++j) {
    if (kind[j] != Kind::fluid || ba.size(j) == 0) continue;
    // Adami et al. (2012), eq. 27, with the body force alone: the boundary's own acceleration
    // term (g - a_j) is left out, because the soil particle's acceleration is itself the
    // result of this pressure, and the loop through it is unstable for a light soil particle
    // inside the water (a slide entering at 3 m/s blew up with it).
    double sum_w = 0, sum_p = 0;
    for (const std::uint32_t* it = ba.begin(j); it != ba.end(j); ++it) {
      const std::uint32_t i = *it;
      double r2 = 0, gx = 0;
      for (int d = 0; d < D; ++d) {
        const double dx = xs[D * j + d] - x[D * i + d];
        r2 += dx * dx;
        gx += g[d] * dx;
      }
      const double w = kernel.w(std::sqrt(r2));
      sum_w += w;
      sum_p += (p[i] + rho[i] * gx) * w;
    }
    if (sum_w > 0) {
      pj[j] = sum_p / sum_w;
      if (on) on[j] = 1;
    }
  }
}

void WaterSoilInteraction::prepare(const ParticleSet& water, const ParticleSet& soil,
                                   const CrossLists& lists) {
  with_kernel(env_, [&](const auto& k) { extrapolate(water, soil, lists.ba, k, p_, &has_); });
  const std::size_t n = p_.size();
  rho_.assign(n, water_.rest_density());
  for (std::size_t j = 0; j < n; ++j)
    if (has_[j]) rho_[j] = water_.density(p_[j]);
}

template <class K>
void WaterSoilInteraction::forces(ParticleSet& water, ParticleSet& soil, const CrossLists& lists,
                                  const K& kernel) {
  constexpr int D = K::dimension;
  const double* x = water.data(Field::position);
  const double* v = water.data(Field::velocity);
  const double* m = water.data(Field::mass);
  const double* rho = water.data(Field::density);
  const double* p = water.data(Field::pressure);
  double* acc = water.data(Field::acceleration);
  const double* xs = soil.data(Field::position);
  const double* vs = soil.data(Field::velocity);
  const double* ms = soil.data(Field::mass);
  const double* rhos = soil.data(Field::density);
  double* accs = soil.data(Field::acceleration);
  const double* pj_w = p_.data();
  const double* rhoj_w = rho_.data();
  const double rho0 = water_.rest_density(), h = env_.h, eta2 = 0.01 * h * h;
  const double alpha_c0 = water_.alpha_pi() * water_.sound_speed(), beta = water_.beta_pi();
  const double four_nu = 4.0 * water_.viscosity();
  // The water's acceleration from soil particle j (the water module's pair term with j as a
  // boundary particle of water mass rho_0 V_j), added to t; returns mu_ij.
  auto pair = [&](std::size_t i, std::size_t j, double* t) {
    double dx[3] = {0, 0, 0}, dv[3] = {0, 0, 0}, r2 = 0, vx = 0;
    for (int d = 0; d < D; ++d) {
      dx[d] = x[D * i + d] - xs[D * j + d];
      dv[d] = v[D * i + d] - vs[D * j + d];
      r2 += dx[d] * dx[d];
      vx += dv[d] * dx[d];
    }
    const double F = kernel.gradient_factor(std::sqrt(r2));
    const double m_j = rho0 * ms[j] / rhos[j], rho_i = rho[i], rho_j = rhoj_w[j];
    const double inv_r2 = 1.0 / (r2 + eta2);
    const double mu = vx < 0 ? h * vx * inv_r2 : 0.0;
    const double pi_ij = (-alpha_c0 * mu + beta * mu * mu) * 2.0 / (rho_i + rho_j);
    const double s = m_j * ((p[i] + pj_w[j]) / (rho_i * rho_j) + pi_ij) * F;
    const double lam = m_j * four_nu * F * r2 * inv_r2 / (rho_i + rho_j);
    for (int d = 0; d < D; ++d) t[d] = lam * dv[d] - s * dx[d];
    return -mu;
  };
  double mu_max = 0;
  const std::size_t nw = water.n_active();
#pragma omp parallel for schedule(dynamic, 256) reduction(max : mu_max)
  for (std::size_t i = 0; i < nw; ++i) {
    if (water.kind()[i] != Kind::fluid || lists.ab.size(i) == 0) continue;
    double a[3] = {0, 0, 0};
    for (const std::uint32_t* it = lists.ab.begin(i); it != lists.ab.end(i); ++it) {
      double t[3] = {0, 0, 0};
      mu_max = std::max(mu_max, pair(i, *it, t));
      for (int d = 0; d < D; ++d) a[d] += t[d];
    }
    for (int d = 0; d < D; ++d) acc[D * i + d] += a[d];
  }
  const std::size_t ns = soil.n_active();
#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t j = 0; j < ns; ++j) {
    if (soil.kind()[j] != Kind::fluid || lists.ba.size(j) == 0) continue;
    double a[3] = {0, 0, 0};
    for (const std::uint32_t* it = lists.ba.begin(j); it != lists.ba.end(j); ++it) {
      const std::uint32_t i = *it;
      double t[3] = {0, 0, 0};
      pair(i, j, t);
      const double ratio = m[i] / ms[j];
      for (int d = 0; d < D; ++d) a[d] -= ratio * t[d];
    }
    for (int d = 0; d < D; ++d) accs[D * j + d] += a[d];
  }
  mu_max_ = mu_max;
}

void WaterSoilInteraction::interact(ParticleSet& water, ParticleSet& soil, const CrossLists& lists) {
  with_kernel(env_, [&](const auto& k) { forces(water, soil, lists, k); });
}

double WaterSoilInteraction::stable_time_step() const {
  const double h = env_.h;
  double dt = h / (water_.sound_speed() + mu_max_);
  if (water_.viscosity() > 0) dt = std::min(dt, 0.125 * h * h / water_.viscosity());
  return dt;
}

nlohmann::json WaterSoilInteraction::report() const {
  return {{"water",
           "sees the soil as a moving boundary (pressure extrapolated as at the walls, "
           "Adami et al. 2012), with the water module's pair terms"},
          {"soil",
           "carries the opposite pair forces: the water pressure as a traction on its "
           "surface (impermeable, total stress)"},
          {"initial state", "the water above each soil column adds to its K0 stress"},
          {"pore flow", soil_.takes_free_water()
                            ? "the consolidating soil's drained surface under the water takes "
                              "the water's pressure there as its pore pressure"
                            : "none (the soil has no drained pore flow)"}};
}

}  // namespace geohazard::sph
