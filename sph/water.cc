#include "sph/water.h"

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "core/parameters.h"
#include "sph/pair_simd.h"

namespace geohazard::sph {

namespace {
const char* const section = "sph.water";

double tait_power(double x, double gamma) {
  if (gamma == 7.0) {
    const double x2 = x * x;
    return x2 * x2 * x2 * x;
  }
  return std::pow(x, gamma);
}
}  // namespace

void WaterModule::declare_parameters(core::ParameterSchema& s) {
  s.add_real(section, "density", 1000, 1, 1e5, "kg/m3", "rest density rho_0 of the fluid");
  s.add_real(section, "sound_speed", 0, 0, 1e5, "m/s",
             "numerical sound speed c_0; 0 takes sound_speed_factor * sqrt(g H) with H the "
             "deepest initial fluid column");
  s.add_real(section, "sound_speed_factor", 20, 1, 1000, "-",
             "c_0 / sqrt(g H) when sound_speed is 0 (20 as in DualSPHysics' coefsound)");
  s.add_real(section, "tait_exponent", 7, 1, 20, "-", "exponent gamma of the Tait equation");
  s.add_real(section, "background_pressure", 0, -1e9, 1e9, "Pa",
             "pressure p_0 added to the Tait pressure");
  s.add_real(section, "cavitation_pressure", -1e5, -1e12, 0, "Pa",
             "lowest pressure the water holds, in the gauge of the pressure (the atmosphere at "
             "0): the Tait pressure is cut off there, as water cavitates near -99 kPa gauge at "
             "20 C. It bounds the tension that draws a water particle caught under a soil body "
             "into the wall, or a splash droplet onto it (docs/design.md, \"The wall surface as "
             "a constraint\"); -1e12 for none");
  s.add_real(section, "alpha_pi", 0.02, 0, 10, "-",
             "artificial viscosity coefficient alpha_pi (Monaghan 1992)");
  s.add_real(section, "beta_pi", 0, 0, 10, "-", "artificial viscosity coefficient beta_pi");
  s.add_real(section, "viscosity", 0, 0, 1e3, "m2/s",
             "laminar kinematic viscosity nu (Morris et al. 1997 operator); 0 for none");
  s.add_selection(section, "density_diffusion", "fourtakas", "none|molteni|fourtakas",
                  "delta-SPH density diffusion: none, Molteni & Colagrossi 2009, or Fourtakas "
                  "et al. 2019 (hydrostatic part removed)");
  s.add_real(section, "delta", 0.1, 0, 1, "-", "density diffusion coefficient delta");
  s.add_selection(section, "wall_slip", "no_slip", "free_slip|no_slip",
                  "fluid-wall condition: no_slip mirrors the extrapolated fluid velocity (Adami "
                  "et al. 2012), free_slip has no viscous wall force");
}

WaterModule::WaterModule(const core::Parameters& prm, const Environment& env) : env_(env) {
  rho0_ = prm.real("sph.water.density");
  gamma_ = prm.real("sph.water.tait_exponent");
  const double g = std::sqrt(env.gravity[0] * env.gravity[0] + env.gravity[1] * env.gravity[1] +
                             env.gravity[2] * env.gravity[2]);
  c0_ = prm.real("sph.water.sound_speed");
  if (c0_ <= 0)
    c0_ = prm.real("sph.water.sound_speed_factor") * std::sqrt(std::max(g, 1e-12) * env.reference_depth);
  B_ = c0_ * c0_ * rho0_ / gamma_;
  p0_ = prm.real("sph.water.background_pressure");
  p_cavitation_ = prm.real("sph.water.cavitation_pressure");
  alpha_pi_ = prm.real("sph.water.alpha_pi");
  beta_pi_ = prm.real("sph.water.beta_pi");
  nu_ = prm.real("sph.water.viscosity");
  delta_ = prm.real("sph.water.delta");
  const std::string d = prm.text("sph.water.density_diffusion");
  diffusion_ = d == "none" ? Diffusion::none : d == "molteni" ? Diffusion::molteni : Diffusion::fourtakas;
  if (delta_ == 0) diffusion_ = Diffusion::none;
  no_slip_ = prm.text("sph.water.wall_slip") == "no_slip";
}

std::vector<Field> WaterModule::fields() const {
  std::vector<Field> f{Field::pressure, Field::acceleration, Field::density_rate};
  if (no_slip_) f.push_back(Field::wall_velocity);
  return f;
}

double WaterModule::pressure(double rho) const {
  return std::max(B_ * (tait_power(rho / rho0_, gamma_) - 1.0) + p0_, p_cavitation_);
}

double WaterModule::density(double p) const {
  const double x = std::max((p - p0_) / B_ + 1.0, 1e-6);
  return rho0_ * std::pow(x, 1.0 / gamma_);
}

void WaterModule::initialize(ParticleSet& ps) {
  // The geometry writes the initial (e.g. hydrostatic) pressure; the density follows from Tait.
  const std::size_t n = ps.size();
  double* rho = ps.data(Field::density);
  const double* p = ps.data(Field::pressure);
  const std::int32_t* kind = ps.kind();
  for (std::size_t i = 0; i < n; ++i) rho[i] = kind[i] == Kind::fluid ? density(p[i]) : rho0_;
}

template <class K>
void WaterModule::extrapolate_walls(ParticleSet& ps, const NeighbourList& nl, const K& kernel) {
  constexpr int D = K::dimension;
  const std::size_t n = ps.n_active();
  const double* x = ps.data(Field::position);
  const double* v = ps.data(Field::velocity);
  double* rho = ps.data(Field::density);
  double* p = ps.data(Field::pressure);
  double* vw = no_slip_ ? ps.data(Field::wall_velocity) : nullptr;
  const std::int32_t* kind = ps.kind();
  const double g0 = env_.gravity[0], g1 = env_.gravity[1], g2 = env_.gravity[2];
#pragma omp parallel for schedule(dynamic, 512)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::wall) continue;
    const double xi0 = x[D * i], xi1 = x[D * i + 1], xi2 = D == 3 ? x[D * i + 2] : 0.0;
    double sum_w = 0, sum_p = 0, sum_v0 = 0, sum_v1 = 0, sum_v2 = 0;
    {
      // A wall particle's list holds its fluid neighbours only.
      const std::uint32_t* list = nl.begin(i);
      const std::size_t n_j = nl.size(i);
#pragma omp simd reduction(+ : sum_w, sum_p, sum_v0, sum_v1, sum_v2)
      for (std::size_t k = 0; k < n_j; ++k) {
        const std::uint32_t j = list[k];
        const double dx0 = xi0 - x[D * j], dx1 = xi1 - x[D * j + 1];
        const double dx2 = D == 3 ? xi2 - x[D * j + 2] : 0.0;
        const double w = kernel.w(std::sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2));
        sum_w += w;
        // Adami et al. 2012, eq. 27, for a fixed wall (a_w = 0): p_f + rho_f g . x_wf.
        sum_p += (p[j] + rho[j] * (g0 * dx0 + g1 * dx1 + g2 * dx2)) * w;
        sum_v0 += v[D * j] * w;
        sum_v1 += v[D * j + 1] * w;
        if constexpr (D == 3) sum_v2 += v[D * j + 2] * w;
      }
    }
    const double sv[3] = {sum_v0, sum_v1, sum_v2};
    if (sum_w > 0) {
      p[i] = sum_p / sum_w;
      if (vw)
        for (int d = 0; d < D; ++d) vw[D * i + d] = -sv[d] / sum_w;  // 2 v_w - v~, v_w = 0
    } else {
      p[i] = p0_;
      if (vw)
        for (int d = 0; d < D; ++d) vw[D * i + d] = 0;
    }
    rho[i] = density(p[i]);
  }
}

void WaterModule::prepare(ParticleSet& ps, const NeighbourList& nl) {
  const std::size_t n = ps.n_active();
  const double* rho = ps.data(Field::density);
  double* p = ps.data(Field::pressure);
  const std::int32_t* kind = ps.kind();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == Kind::fluid) p[i] = pressure(rho[i]);
  with_kernel(env_, [&](const auto& k) { extrapolate_walls(ps, nl, k); });
}

template <class K>
void WaterModule::continuity_with(ParticleSet& ps, const NeighbourList& nl, const K& kernel) {
  constexpr int D = K::dimension;
  const std::size_t n = ps.n_active();
  const double* x = ps.data(Field::position);
  const double* v = ps.data(Field::velocity);
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  double* drho = ps.data(Field::density_rate);
  const std::int32_t* kind = ps.kind();
  const double h = env_.h;
  const double diffusion = diffusion_ == Diffusion::none ? 0.0 : 2.0 * delta_ * h * c0_;
  // Hydrostatic density difference rho^H_j - rho^H_i = -rho_0 g . x_ij / c_0^2 (linearised Tait).
  const double hydro = diffusion_ == Diffusion::fourtakas ? rho0_ / (c0_ * c0_) : 0.0;
  const double hg0 = hydro * env_.gravity[0], hg1 = hydro * env_.gravity[1],
               hg2 = hydro * env_.gravity[2];

#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) {
      drho[i] = 0;
      continue;
    }
    const double xi0 = x[D * i], xi1 = x[D * i + 1], xi2 = D == 3 ? x[D * i + 2] : 0.0;
    const double vi0 = v[D * i], vi1 = v[D * i + 1], vi2 = D == 3 ? v[D * i + 2] : 0.0;
    const double rho_i = rho[i];
#if defined(__AVX2__)
    if constexpr (std::is_same_v<K, WendlandC2<2>>) {
      using simd::broadcast;
      const __m256d xi0v = broadcast(xi0), xi1v = broadcast(xi1), vi0v = broadcast(vi0),
                    vi1v = broadcast(vi1), rho_iv = broadcast(rho_i), hg0v = broadcast(hg0),
                    hg1v = broadcast(hg1);
      __m256d div4 = _mm256_setzero_pd(), diff4 = _mm256_setzero_pd();
      simd::for_groups(nl.begin(i), nl.size(i), i, [&](const std::uint32_t* j) {
        const auto [dx0, dx1, r2, vj0, vj1] = simd::pairs(x, v, j, xi0v, xi1v);
        const __m256d F = kernel.gradient_factor(_mm256_sqrt_pd(r2));
        const __m256d rho_j = simd::gather(rho, j);
        const __m256d VF = simd::gather(m, j) / rho_j * F;
        div4 += ((vi0v - vj0) * dx0 + (vi1v - vj1) * dx1) * VF;
        diff4 -= simd::fluid(kind, j) * (rho_j - rho_iv + (hg0v * dx0 + hg1v * dx1)) * VF;
      });
      drho[i] = rho_i * simd::sum(div4) + diffusion * simd::sum(diff4);
      continue;
    }
#endif
    double div = 0, diff = 0;
    {
      const std::uint32_t* list = nl.begin(i);
      const std::size_t n_j = nl.size(i);
#pragma omp simd reduction(+ : div, diff)
      for (std::size_t k = 0; k < n_j; ++k) {
        const std::uint32_t j = list[k];
        const double dx0 = xi0 - x[D * j], dx1 = xi1 - x[D * j + 1];
        const double dx2 = D == 3 ? xi2 - x[D * j + 2] : 0.0;
        const double F = kernel.gradient_factor(std::sqrt(dx0 * dx0 + dx1 * dx1 + dx2 * dx2));
        const double VF = m[j] / rho[j] * F;  // V_j F_ij, grad_i W_ij = F_ij x_ij
        // Fixed walls have v = 0, so the same expression serves fluid and wall neighbours.
        const double dv0 = vi0 - v[D * j], dv1 = vi1 - v[D * j + 1];
        const double dv2 = D == 3 ? vi2 - v[D * j + 2] : 0.0;
        div += (dv0 * dx0 + dv1 * dx1 + dv2 * dx2) * VF;
        const double fluid = kind[j] == Kind::fluid ? 1.0 : 0.0;
        diff -= fluid * (rho[j] - rho_i + (hg0 * dx0 + hg1 * dx1 + hg2 * dx2)) * VF;
      }
    }
    drho[i] = rho_i * div + diffusion * diff;
  }
}

void WaterModule::configuration_rates(ParticleSet& ps, const NeighbourList& nl) {
  with_kernel(env_, [&](const auto& k) { continuity_with(ps, nl, k); });
}

void WaterModule::update_configuration(ParticleSet& ps, double dt) {
  const std::size_t n = ps.n_active();
  double* rho = ps.data(Field::density);
  const double* drho = ps.data(Field::density_rate);
  const std::int32_t* kind = ps.kind();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i)
    if (kind[i] == Kind::fluid) rho[i] += dt * drho[i];
}

template <class K>
void WaterModule::momentum_with(ParticleSet& ps, const NeighbourList& nl, const K& kernel) {
  constexpr int D = K::dimension;
  const std::size_t n = ps.n_active();
  const double* x = ps.data(Field::position);
  const double* v = ps.data(Field::velocity);
  const double* m = ps.data(Field::mass);
  const double* rho = ps.data(Field::density);
  const double* p = ps.data(Field::pressure);
  // Velocity a wall shows to the viscous terms: the mirrored fluid velocity for no slip; for
  // free slip the walls take no part in them (masked below).
  const double* v_wall = no_slip_ ? ps.data(Field::wall_velocity) : v;
  const double wall_viscous = no_slip_ ? 1.0 : 0.0;
  double* acc = ps.data(Field::acceleration);
  const std::int32_t* kind = ps.kind();
  const double h = env_.h;
  const double eta2 = 0.01 * h * h;
  const double alpha_c0 = alpha_pi_ * c0_;
  const double beta = beta_pi_;
  const double four_nu = 4.0 * nu_;
  double mu_max = 0;

#pragma omp parallel for schedule(dynamic, 256) reduction(max : mu_max)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) {
      for (int d = 0; d < D; ++d) acc[D * i + d] = 0;
      continue;
    }
    const double xi0 = x[D * i], xi1 = x[D * i + 1], xi2 = D == 3 ? x[D * i + 2] : 0.0;
    const double vi0 = v[D * i], vi1 = v[D * i + 1], vi2 = D == 3 ? v[D * i + 2] : 0.0;
    const double rho_i = rho[i], p_i = p[i];
#if defined(__AVX2__)
    if constexpr (std::is_same_v<K, WendlandC2<2>>) {
      using simd::broadcast;
      const __m256d xi0v = broadcast(xi0), xi1v = broadcast(xi1), vi0v = broadcast(vi0),
                    vi1v = broadcast(vi1), rho_iv = broadcast(rho_i), p_iv = broadcast(p_i),
                    one = broadcast(1.0), zero = _mm256_setzero_pd(), hv = broadcast(h),
                    eta2v = broadcast(eta2), alpha_c0v = broadcast(alpha_c0),
                    betav = broadcast(beta), four_nuv = broadcast(four_nu),
                    wall_viscousv = broadcast(wall_viscous);
      __m256d a0v = zero, a1v = zero, mu4 = zero;
      simd::for_groups(nl.begin(i), nl.size(i), i, [&](const std::uint32_t* j) {
        auto [dx0, dx1, r2, vj0, vj1] = simd::pairs(x, v, j, xi0v, xi1v);
        const __m256d f_j = simd::fluid(kind, j);
        if (no_slip_) {
          // Blend in the wall velocity as the scalar loop does; for free slip v_wall = v.
          __m256d wj0, wj1;
          simd::gather2(v_wall, j, wj0, wj1);
          const __m256d w_j = one - f_j;
          vj0 = f_j * vj0 + w_j * wj0;
          vj1 = f_j * vj1 + w_j * wj1;
        }
        const __m256d F = kernel.gradient_factor(_mm256_sqrt_pd(r2));
        const __m256d rho_j = simd::gather(rho, j), m_j = simd::gather(m, j);
        const __m256d viscous = f_j + (one - f_j) * wall_viscousv;
        const __m256d dv0 = vi0v - vj0, dv1 = vi1v - vj1;
        const __m256d vx = dv0 * dx0 + dv1 * dx1;
        const __m256d inv_r2 = one / (r2 + eta2v);
        const __m256d mu =
            _mm256_and_pd(_mm256_cmp_pd(vx, zero, _CMP_LT_OQ), viscous * hv * vx * inv_r2);
        const __m256d rho_sum = rho_iv + rho_j;
        const __m256d pi_ij = (betav * mu * mu - alpha_c0v * mu) * broadcast(2.0) / rho_sum;
        mu4 = _mm256_max_pd(mu4, zero - mu);
        const __m256d s_ij = m_j * ((p_iv + simd::gather(p, j)) / (rho_iv * rho_j) + pi_ij) * F;
        const __m256d lam = viscous * m_j * four_nuv * F * r2 * inv_r2 / rho_sum;
        a0v += lam * dv0 - s_ij * dx0;
        a1v += lam * dv1 - s_ij * dx1;
      });
      acc[D * i] = simd::sum(a0v);
      acc[D * i + 1] = simd::sum(a1v);
      mu_max = std::max(mu_max, simd::max(mu4));
      continue;
    }
#endif
    double a0 = 0, a1 = 0, a2 = 0, mu_i = 0;
    {
      const std::uint32_t* list = nl.begin(i);
      const std::size_t n_j = nl.size(i);
#pragma omp simd reduction(+ : a0, a1, a2) reduction(max : mu_i)
      for (std::size_t k = 0; k < n_j; ++k) {
        const std::uint32_t j = list[k];
        const double dx0 = xi0 - x[D * j], dx1 = xi1 - x[D * j + 1];
        const double dx2 = D == 3 ? xi2 - x[D * j + 2] : 0.0;
        const double r2 = dx0 * dx0 + dx1 * dx1 + dx2 * dx2;
        const double F = kernel.gradient_factor(std::sqrt(r2));  // zero past the support
        const double rho_j = rho[j], m_j = m[j];
        const bool fluid_j = kind[j] == Kind::fluid;
        const double viscous = fluid_j ? 1.0 : wall_viscous;
        // The fluid or the wall velocity of j, blended with the weights 1 and 0 (exact for
        // finite velocities) rather than selected: GCC sinks the loads of a select into
        // branches, which keeps the loop from vectorising.
        const double f_j = fluid_j ? 1.0 : 0.0, w_j = 1.0 - f_j;
        const double dv0 = vi0 - (f_j * v[D * j] + w_j * v_wall[D * j]);
        const double dv1 = vi1 - (f_j * v[D * j + 1] + w_j * v_wall[D * j + 1]);
        const double dv2 =
            D == 3 ? vi2 - (f_j * v[D * j + 2] + w_j * v_wall[D * j + 2]) : 0.0;
        const double vx = dv0 * dx0 + dv1 * dx1 + dv2 * dx2;
        const double inv_r2 = 1.0 / (r2 + eta2);
        // Monaghan (1992) artificial viscosity, active for approaching pairs.
        const double mu = vx < 0 ? viscous * h * vx * inv_r2 : 0.0;
        const double pi_ij = (-alpha_c0 * mu + beta * mu * mu) * 2.0 / (rho_i + rho_j);
        mu_i = std::max(mu_i, -mu);
        const double s = m_j * ((p_i + p[j]) / (rho_i * rho_j) + pi_ij) * F;
        // Laminar viscosity, Morris et al. (1997) in the form of Lo & Shao (2002).
        const double lam = viscous * m_j * four_nu * F * r2 * inv_r2 / (rho_i + rho_j);
        a0 += lam * dv0 - s * dx0;
        a1 += lam * dv1 - s * dx1;
        if constexpr (D == 3) a2 += lam * dv2 - s * dx2;
      }
    }
    acc[D * i] = a0;
    acc[D * i + 1] = a1;
    if constexpr (D == 3) acc[D * i + 2] = a2;
    mu_max = std::max(mu_max, mu_i);
  }
  mu_max_ = mu_max;
}

void WaterModule::interact(ParticleSet& ps, const NeighbourList& nl) {
  with_kernel(env_, [&](const auto& k) { momentum_with(ps, nl, k); });
}

double WaterModule::stable_time_step(const ParticleSet&) const {
  const double h = env_.h;
  double dt = h / (c0_ + mu_max_);  // sound speed and artificial viscosity (Monaghan 1992)
  if (nu_ > 0) dt = std::min(dt, 0.125 * h * h / nu_);
  return dt;
}

nlohmann::json WaterModule::report() const {
  return {{"rest_density [kg/m3]", rho0_},
          {"sound_speed [m/s]", c0_},
          {"tait_exponent", gamma_},
          {"tait_stiffness [Pa]", B_},
          {"cavitation_pressure [Pa]", p_cavitation_},
          {"alpha_pi", alpha_pi_},
          {"beta_pi", beta_pi_},
          {"viscosity [m2/s]", nu_},
          {"density_diffusion",
           diffusion_ == Diffusion::none ? "none"
           : diffusion_ == Diffusion::molteni ? "molteni" : "fourtakas"},
          {"delta", delta_},
          {"wall_slip", no_slip_ ? "no_slip" : "free_slip"}};
}

}  // namespace geohazard::sph
