// The SPH soil module: scene keys, initial stress, the per-particle stress update, time step
// and report. The pair loops are in soil_pairs.cc.
#include "sph/soil.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/hdf5_file.h"
#include "core/log.h"
#include "core/parameters.h"

namespace geohazard::sph {

namespace {
const char* const section = "sph.soil";
constexpr double degree = M_PI / 180.0;

materials::Strength read_strength(const core::Parameters& prm) {
  materials::Strength s;
  s.c0 = prm.real("sph.soil.cohesion");
  s.phi0 = prm.real("sph.soil.friction_angle") * degree;
  s.psi = prm.real("sph.soil.dilation_angle") * degree;
  s.cr = prm.real("sph.soil.residual_cohesion");
  s.phir = prm.real("sph.soil.residual_friction_angle") * degree;
  s.tension_cutoff = prm.real("sph.soil.tension_cutoff");
  const std::string law = prm.text("sph.soil.softening");
  s.softening = law == "linear"        ? materials::SofteningLaw::linear
                : law == "exponential" ? materials::SofteningLaw::exponential
                                       : materials::SofteningLaw::none;
  s.eps_r = prm.real("sph.soil.softening_strain");
  if (s.softening == materials::SofteningLaw::none) {
    s.cr = s.c0;
    s.phir = s.phi0;
  }
  return s;
}

materials::DruckerPragerMatch read_match(const core::Parameters& prm) {
  const std::string m = prm.text("sph.soil.dp_match");
  return m == "outer"   ? materials::DruckerPragerMatch::outer
         : m == "inner" ? materials::DruckerPragerMatch::inner
                        : materials::DruckerPragerMatch::plane_strain;
}

[[maybe_unused]] const char* match_name(materials::DruckerPragerMatch m) {
  switch (m) {
    case materials::DruckerPragerMatch::outer:
      return "outer";
    case materials::DruckerPragerMatch::inner:
      return "inner";
    default:
      return "plane_strain";
  }
}
}  // namespace

SoilLaw::SoilLaw(Model model, const materials::Elasticity& elasticity,
                 const materials::Strength& strength, materials::DruckerPragerMatch match)
    : model_(model), elasticity_(elasticity) {
#ifndef GEOHAZARD_SOIL_NO_DP
  if (model == Model::drucker_prager) dp_.emplace(elasticity, strength, match);
#else
  (void)strength, (void)match;
#endif
}

void SoilModule::declare_parameters(core::ParameterSchema& s) {
  s.add_real(section, "density", 2000, 1, 1e5, "kg/m3", "initial density rho_0 of the soil");
  s.add_real(section, "youngs_modulus", 1e7, 1, 1e12, "Pa", "Young's modulus E");
  s.add_real(section, "poisson_ratio", 0.3, 0, 0.499, "-", "Poisson's ratio nu");
  s.add_selection(section, "model", "drucker_prager", "elastic|drucker_prager",
                  "constitutive law: linear elastic, or Drucker-Prager elasto-plastic "
                  "(materials/drucker_prager.h)");
  s.add_real(section, "cohesion", 0, 0, 1e9, "Pa", "peak cohesion intercept c'_0");
  s.add_real(section, "friction_angle", 30, 0, 70, "deg", "peak friction angle phi'_0");
  s.add_real(section, "dilation_angle", 0, 0, 70, "deg",
             "dilation angle psi (0 <= psi <= phi'_0; psi = phi'_0 is associated flow)");
  s.add_selection(section, "softening", "none", "none|linear|exponential",
                  "strain softening of c' and tan(phi') against the accumulated deviatoric "
                  "plastic strain (materials/strength.h)");
  s.add_real(section, "residual_cohesion", 0, 0, 1e9, "Pa",
             "residual cohesion c'_r (softening only)");
  s.add_real(section, "residual_friction_angle", 0, 0, 70, "deg",
             "residual friction angle phi'_r (softening only)");
  s.add_real(section, "softening_strain", 0.1, 1e-9, 1e3, "-",
             "softening strain eps_p,r: end (linear) or e-folding (exponential) of the softening");
  s.add_real(section, "tension_cutoff", -1, -1, 1e9, "Pa",
             "tensile strength sigma_t capping I1/3; -1 takes the apex of the cone");
  s.add_selection(section, "dp_match", "plane_strain", "plane_strain|outer|inner",
                  "Drucker-Prager match to Mohr-Coulomb (Bui et al. 2008 eq. 22 for plane strain)");
  s.add_real(section, "alpha_pi", 0.1, 0, 10, "-",
             "artificial viscosity alpha_pi with the P-wave speed (Monaghan 1992)");
  s.add_real(section, "beta_pi", 0, 0, 10, "-", "artificial viscosity beta_pi");
  s.add_bool(section, "artificial_stress", true,
             "artificial stress against the tensile instability (Gray et al. 2001)");
  s.add_real(section, "artificial_stress_epsilon", 0.5, 0, 10, "-",
             "artificial stress coefficient epsilon");
  s.add_real(section, "artificial_stress_eta", 2.55, 1, 10, "-",
             "exponent eta of f_ij = W_ij / W(dp) (2.55 in Bui et al. 2008)");
  s.add_bool(section, "kernel_correction", false,
             "kernel-gradient correction L_i (Bonet & Lok 1999) in the velocity gradient and, "
             "symmetrised, in the momentum equation");
  s.add_selection(section, "wall_condition", "no_slip", "free_slip|no_slip|friction",
                  "soil-wall condition: free_slip (a plane of symmetry: the wall particles lend "
                  "the soil velocity at their mirror images with the normal part reversed, and "
                  "no tangential wall force), no_slip (walls at rest in the velocity gradient), "
                  "friction (free_slip plus Coulomb friction: tangential traction <= tan(delta) "
                  "times the normal one)");
  s.add_real(section, "wall_friction_angle", 20, 0, 89, "deg",
             "basal friction angle delta of wall_condition = friction");
  s.add_selection(section, "initial_stress", "k0", "k0|zero|file",
                  "initial effective stress: sigma_v = -rho_0 g depth below the top of each "
                  "block and sigma_h = K0 sigma_v; zero; or read from initial_stress_file");
  s.add_real(section, "k0", 0, 0, 10, "-",
             "coefficient of lateral earth pressure at rest K0; 0 takes nu / (1 - nu)");
  s.add_text(section, "initial_stress_file", "",
             "HDF5 file with a dataset 'stress' of 6 values (xx, yy, zz, xy, yz, xz [Pa]) per "
             "soil particle in particle id order (initial_stress = file); empty takes the "
             "stress of geometry.particle_file");
  s.add_real(section, "local_damping", 0, 0, 1, "-",
             "local damping coefficient xi_l (a -= xi_l |a + b| sign v); 0 during runout");
  s.add_real(section, "viscous_damping", 0, 0, 1e6, "1/s",
             "viscous damping coefficient C_d (a -= C_d v); 0 during runout");
}

SoilModule::SoilModule(const core::Parameters& prm, const Environment& env)
    : env_(env),
      source_file_(prm.source_file()),
      rho0_(prm.real("sph.soil.density")),
      law_(prm.text("sph.soil.model") == "elastic" ? SoilLaw::Model::elastic
                                                   : SoilLaw::Model::drucker_prager,
           materials::Elasticity{prm.real("sph.soil.youngs_modulus"),
                                 prm.real("sph.soil.poisson_ratio")},
           read_strength(prm), read_match(prm)) {
  const std::string& file = source_file_;
  const materials::Strength st = read_strength(prm);
  if (law_.model() == SoilLaw::Model::drucker_prager) {
    if (st.psi > st.phi0 + 1e-12)
      throw core::InputError(file, "sph.soil.dilation_angle",
                             "must not exceed the friction angle phi'_0");
    if (st.softening != materials::SofteningLaw::none && (st.cr > st.c0 || st.phir > st.phi0))
      throw core::InputError(file, "sph.soil.residual_friction_angle",
                             "residual strength (c'_r, phi'_r) must not exceed the peak (c'_0, "
                             "phi'_0)");
  }
  const auto& el = law_.elasticity();
  c_p_ = el.p_wave_speed(rho0_);
  k0_ = prm.real("sph.soil.k0");
  if (k0_ == 0) k0_ = el.k0();
  const std::string init = prm.text("sph.soil.initial_stress");
  initial_stress_ = init == "zero"   ? InitialStress::zero
                    : init == "file" ? InitialStress::file
                                     : InitialStress::k0;
  initial_stress_file_ = prm.text("sph.soil.initial_stress_file");
  // Without a file of its own the stress comes with the particles of geometry.particle_file.
  if (initial_stress_file_.empty()) initial_stress_file_ = env.particle_file;
  if (initial_stress_ == InitialStress::file) {
    if (initial_stress_file_.empty())
      throw core::InputError(file, "sph.soil.initial_stress_file",
                             "initial_stress = file needs a file name (here or in "
                             "geometry.particle_file)");
    // Opened here, before any output is written, so that a bad file leaves nothing behind.
    const core::Hdf5Reader in(initial_stress_file_);
    if (!in.has("stress"))
      throw core::InputError(initial_stress_file_, "stress",
                             "dataset 'stress' (6 values per soil particle) not found");
  }
  alpha_pi_ = prm.real("sph.soil.alpha_pi");
  beta_pi_ = prm.real("sph.soil.beta_pi");
  artificial_stress_ = prm.boolean("sph.soil.artificial_stress");
  as_epsilon_ = prm.real("sph.soil.artificial_stress_epsilon");
  as_eta_ = prm.real("sph.soil.artificial_stress_eta");
  with_kernel(env_, [&](const auto& k) { w_dp_ = k.w(env_.dp); });
  kernel_correction_ = prm.boolean("sph.soil.kernel_correction");
  const std::string wall = prm.text("sph.soil.wall_condition");
  wall_ = wall == "free_slip"  ? Wall::free_slip
          : wall == "friction" ? Wall::friction
                               : Wall::no_slip;
  tan_delta_ = std::tan(prm.real("sph.soil.wall_friction_angle") * degree);
  xi_l_ = prm.real("sph.soil.local_damping");
  c_d_ = prm.real("sph.soil.viscous_damping");
}

std::vector<Field> SoilModule::fields() const {
  std::vector<Field> f{Field::pressure,          Field::acceleration,
                       Field::density_rate,      Field::stress,
                       Field::plastic_strain,    Field::volumetric_plastic_strain,
                       Field::velocity_gradient, Field::wall_mirror};
  if (kernel_correction_) f.push_back(Field::kernel_correction);
  if (artificial_stress_) f.push_back(Field::artificial_stress);
  if (wall_ != Wall::no_slip) {
    f.push_back(Field::wall_image);
    f.push_back(Field::wall_velocity);
  }
  return f;
}

void SoilModule::initialize(ParticleSet& ps) {
  // The geometry writes rho_0 g depth below the top of each block into the pressure field.
  const std::size_t n = ps.size();
  const int up = ps.dim() - 1;
  double* s = ps.data(Field::stress);
  const double* p = ps.data(Field::pressure);
  const std::int32_t* kind = ps.kind();
  double* rho = ps.data(Field::density);
  for (std::size_t i = 0; i < n; ++i) {
    rho[i] = rho0_;
    for (int c = 0; c < 6; ++c) s[6 * i + c] = 0;
    if (kind[i] != Kind::fluid || initial_stress_ != InitialStress::k0) continue;
    const double sv = -p[i];  // tension positive
    for (int c = 0; c < 3; ++c) s[6 * i + c] = k0_ * sv;
    s[6 * i + up] = sv;

  }
  if (initial_stress_ == InitialStress::file) read_initial_stress(ps);
  warn_inadmissible_initial_stress(ps);
  for (std::size_t i = 0; i < n; ++i)
    ps.data(Field::pressure)[i] = -(s[6 * i] + s[6 * i + 1] + s[6 * i + 2]) / 3.0;
}

void SoilModule::warn_inadmissible_initial_stress(const ParticleSet& ps) const {
#ifndef GEOHAZARD_SOIL_NO_DP
  if (law_.model() != SoilLaw::Model::drucker_prager || initial_stress_ == InitialStress::zero)
    return;
  // A K0 below the active ratio (or a file state beyond the cone) is not an equilibrium the soil
  // can hold: every such particle is returned to the cone in the first step, a sudden loss of
  // stress that the scene did not ask for.
  const auto& dp = law_.drucker_prager();
  const double* s = ps.data(Field::stress);
  std::size_t outside = 0, soil = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind()[i] != Kind::fluid) continue;
    ++soil;
    const double* si = s + 6 * i;
    materials::Tensor2 t;
    t << si[0], si[3], si[5], si[3], si[1], si[4], si[5], si[4], si[2];
    const double scale = std::abs(materials::trace(t)) + std::sqrt(materials::j2(t)) + dp.k_c(0);
    if (dp.yield_function(t, 0.0) > 1e-9 * scale) ++outside;
  }
  if (outside == 0) return;
  std::ostringstream m;
  m << (initial_stress_ == InitialStress::k0 ? "sph.soil.k0 = " + std::to_string(k0_)
                                             : "sph.soil.initial_stress_file")
    << ": the initial stress of " << outside << " of " << soil
    << " soil particles lies outside the Drucker-Prager yield surface; they yield in the first "
       "step (for c = 0 a K0 below the active ratio (1 - sin phi) / (1 + sin phi) does this)";
  core::Log::warning(m.str());
#else
  (void)ps;
#endif
}

void SoilModule::read_initial_stress(ParticleSet& ps) const {
  const std::string& path = initial_stress_file_;
  core::Hdf5Reader in(path);
  if (!in.has("stress"))
    throw core::InputError(path, "stress",
                           "dataset 'stress' (6 values per soil particle) not found");
  const std::vector<double> data = in.read_real("stress");
  // Soil particles in id order.
  std::vector<std::pair<std::int32_t, std::size_t>> soil;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind()[i] == Kind::fluid) soil.emplace_back(ps.id()[i], i);
  std::sort(soil.begin(), soil.end());
  if (data.size() != 6 * soil.size()) {
    std::ostringstream m;
    m << "dataset 'stress' holds " << data.size() << " values; the scene has " << soil.size()
      << " soil particles, so " << 6 * soil.size() << " are needed";
    throw core::InputError(path, "stress", m.str());
  }
  double* s = ps.data(Field::stress);
  for (std::size_t k = 0; k < soil.size(); ++k)
    for (int c = 0; c < 6; ++c) {
      const double v = data[6 * k + c];
      if (!std::isfinite(v)) throw core::InputError(path, "stress", "holds a non-finite value");
      s[6 * soil[k].second + c] = v;
    }
}

void SoilModule::update_configuration(ParticleSet& ps, double dt) {
  dt_ = dt;
  const std::size_t n = ps.n_active();
  const int dim = ps.dim();
  double* rho = ps.data(Field::density);
  const double* drho = ps.data(Field::density_rate);
  const double* G = ps.data(Field::velocity_gradient);
  double* s = ps.data(Field::stress);
  double* eps_p = ps.data(Field::plastic_strain);
  double* eps_pv = ps.data(Field::volumetric_plastic_strain);
  const std::int32_t* kind = ps.kind();
  long plastic = 0;
#pragma omp parallel for schedule(static) reduction(+ : plastic)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    rho[i] += dt * drho[i];
    materials::Tensor2 L = materials::Tensor2::Zero();
    for (int a = 0; a < dim; ++a)
      for (int b = 0; b < dim; ++b) L(a, b) = G[9 * i + 3 * a + b];
    const materials::Tensor2 d_eps = 0.5 * dt * (L + L.transpose());
    const materials::Tensor2 d_spin = 0.5 * dt * (L - L.transpose());
    materials::PlasticState state;
    const double* si = s + 6 * i;
    state.stress << si[0], si[3], si[5], si[3], si[1], si[4], si[5], si[4], si[2];
    state.eps_p = eps_p[i];
    state.eps_pv = eps_pv[i];
    if (law_.advance(state, d_eps, d_spin) != materials::Regime::elastic) ++plastic;
    double* so = s + 6 * i;
    const auto& t = state.stress;
    so[0] = t(0, 0), so[1] = t(1, 1), so[2] = t(2, 2);
    so[3] = 0.5 * (t(0, 1) + t(1, 0));
    so[4] = dim == 3 ? 0.5 * (t(1, 2) + t(2, 1)) : 0.0;
    so[5] = dim == 3 ? 0.5 * (t(0, 2) + t(2, 0)) : 0.0;
    eps_p[i] = state.eps_p;
    eps_pv[i] = state.eps_pv;
  }
  plastic_updates_ = std::max(plastic_updates_, plastic);
}

std::size_t SoilModule::bytes() const {
  return has_artificial_stress_.capacity() + has_image_.capacity() +
         (pair_record_.capacity() + volume_.capacity()) * sizeof(double);
}

double SoilModule::stable_time_step(const ParticleSet& ps) const {
  const std::size_t n = ps.n_active();
  const int dim = ps.dim();
  const double* v = ps.data(Field::velocity);
  const std::int32_t* kind = ps.kind();
  double v2max = 0;
#pragma omp parallel for schedule(static) reduction(max : v2max)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    double v2 = 0;
    for (int d = 0; d < dim; ++d) v2 += v[dim * i + d] * v[dim * i + d];
    v2max = std::max(v2max, v2);
  }
  // CFL on the P-wave speed plus the particle speed; artificial viscosity (Monaghan 1992).
  double dt = env_.h / (c_p_ + std::sqrt(v2max) + mu_max_);
  if (c_d_ > 0) dt = std::min(dt, 1.0 / c_d_);  // explicit viscous damping
  return dt;
}

nlohmann::json SoilModule::report() const {
  const auto& el = law_.elasticity();
  nlohmann::json law = {
      {"model", law_.model() == SoilLaw::Model::elastic ? "elastic" : "drucker_prager"},
      {"youngs_modulus [Pa]", el.E},
      {"poisson_ratio", el.nu}};
#ifndef GEOHAZARD_SOIL_NO_DP
  if (law_.model() == SoilLaw::Model::drucker_prager) {
    const auto& dp = law_.drucker_prager();
    const auto& st = dp.strength();
    law["dp_match"] = match_name(dp.match());
    law["cohesion c'_0 [Pa]"] = st.c0;
    law["friction_angle phi'_0 [deg]"] = st.phi0 / degree;
    law["dilation_angle psi [deg]"] = st.psi / degree;
    law["residual_cohesion c'_r [Pa]"] = st.cr;
    law["residual_friction_angle phi'_r [deg]"] = st.phir / degree;
    law["softening"] = st.softening == materials::SofteningLaw::linear        ? "linear"
                       : st.softening == materials::SofteningLaw::exponential ? "exponential"
                                                                              : "none";
    law["softening_strain"] = st.eps_r;
    law["tension_cutoff [Pa]"] = st.tension_cutoff;
    law["alpha_phi"] = dp.alpha_phi(0);
    law["k_c [Pa]"] = dp.k_c(0);
  }
#endif
  return {{"density [kg/m3]", rho0_},
          {"law", law},
          {"p-wave speed c_p [m/s]", c_p_},
          {"initial_stress", initial_stress_ == InitialStress::k0     ? "k0"
                             : initial_stress_ == InitialStress::zero ? "zero"
                                                                      : "file"},
          {"initial_stress_file", initial_stress_file_},
          {"k0", k0_},
          {"alpha_pi", alpha_pi_},
          {"beta_pi", beta_pi_},
          {"artificial_stress", artificial_stress_},
          {"artificial_stress_epsilon", as_epsilon_},
          {"artificial_stress_eta", as_eta_},
          {"kernel_correction", kernel_correction_},
          {"wall_condition", wall_ == Wall::free_slip ? "free_slip"
                             : wall_ == Wall::no_slip ? "no_slip"
                                                      : "friction"},
          {"wall_friction_angle [deg]", std::atan(tan_delta_) / degree},
          {"local_damping xi_l", xi_l_},
          {"viscous_damping C_d [1/s]", c_d_},
          {"most plastic updates in one step", plastic_updates_}};
}

}  // namespace geohazard::sph
