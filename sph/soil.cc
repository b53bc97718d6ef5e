// The SPH soil module: scene keys, materials, the per-particle stress update and time step.
// The initial state is in soil_initial_state.cc, the pair loops in soil_pairs.cc, the pore
// flow in soil_pore_flow.cc and soil_unsaturated.cc, the run.json report in soil_report.cc,
// the law behind each particle's update in soil_law.cc.
#include "sph/soil.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "core/error.h"
#include "core/hdf5_file.h"
#include "core/log.h"
#include "core/parameters.h"
#include "sph/retention_keys.h"

namespace geohazard::sph {

namespace {
const char* const section = "sph.soil";
constexpr double degree = M_PI / 180.0;

/// Keys of a soil material: each named material's section holds a copy of these.
// clang-format off
const std::vector<std::string> material_keys = {
    "density",           "youngs_modulus",          "poisson_ratio",       "model",
    "cohesion",          "friction_angle",          "dilation_angle",      "softening",
    "residual_cohesion", "residual_friction_angle", "softening_strain",    "tension_cutoff",
    "dp_match",          "k0",                      "wall_friction_angle", "hydraulic_conductivity",
    "retention",         "porosity",                "g_a",                 "g_n",
    "g_l",               "residual_saturation",     "k_rel_min",           "kozeny_carman",
    "vertical_hydraulic_conductivity", "rheology",            "limiting_friction_angle",
    "inertial_number_i0", "grain_diameter",         "grain_density"};
// clang-format on

materials::Strength read_strength(const core::Parameters& prm, const std::string& sec) {
  materials::Strength s;
  s.c0 = prm.real(sec + ".cohesion");
  s.phi0 = prm.real(sec + ".friction_angle") * degree;
  s.psi = prm.real(sec + ".dilation_angle") * degree;
  s.cr = prm.real(sec + ".residual_cohesion");
  s.phir = prm.real(sec + ".residual_friction_angle") * degree;
  s.tension_cutoff = prm.real(sec + ".tension_cutoff");
  const std::string law = prm.text(sec + ".softening");
  s.softening = law == "linear"        ? materials::SofteningLaw::linear
                : law == "exponential" ? materials::SofteningLaw::exponential
                                       : materials::SofteningLaw::none;
  s.eps_r = prm.real(sec + ".softening_strain");
  if (s.softening == materials::SofteningLaw::none) {
    s.cr = s.c0;
    s.phir = s.phi0;
  }
  return s;
}

materials::DruckerPragerMatch read_match(const core::Parameters& prm, const std::string& sec) {
  const std::string m = prm.text(sec + ".dp_match");
  return m == "outer"   ? materials::DruckerPragerMatch::outer
         : m == "inner" ? materials::DruckerPragerMatch::inner
                        : materials::DruckerPragerMatch::plane_strain;
}

/// Sections of the materials in index order: sph.soil.NAME for each listed name, or sph.soil.
std::vector<std::pair<std::string, std::string>> material_sections(const core::Parameters& prm) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& name : prm.list("sph.soil.materials"))
    out.emplace_back(name, std::string(section) + "." + name);
  if (out.empty()) out.emplace_back("soil", section);
  return out;
}

SoilLaw::Model read_model(const core::Parameters& prm, const std::string& sec) {
  const std::string m = prm.text(sec + ".model");
  return m == "elastic"        ? SoilLaw::Model::elastic
         : m == "mohr_coulomb" ? SoilLaw::Model::mohr_coulomb
                               : SoilLaw::Model::drucker_prager;
}

/// The mu(I) rheology of a material (inactive for rheology = rate_independent), with tan(phi'_2)
/// reduced by the strength factor F like the static strength.
materials::InertialFriction read_rheology(const core::Parameters& prm, const std::string& sec,
                                          SoilLaw::Model model, const materials::Strength& st,
                                          double F) {
  materials::InertialFriction r;
  if (prm.text(sec + ".rheology") != "mu_i") return r;
  const std::string& file = prm.source_file();
  if (model != SoilLaw::Model::drucker_prager)
    throw core::InputError(file, sec + ".rheology",
                           "the mu(I) rheology is a rate-dependent Drucker-Prager cone: it needs "
                           "model = drucker_prager");
  const double phi2 = prm.real(sec + ".limiting_friction_angle") * degree;
  if (!(std::atan(std::tan(phi2) / F) > st.phi0 * (1 + 1e-12)))
    throw core::InputError(file, sec + ".limiting_friction_angle",
                           "the limiting friction angle phi'_2 of the mu(I) rheology must exceed "
                           "the peak friction angle phi'_0");
  r.tan_phi2 = std::tan(phi2) / F;
  r.i0 = prm.real(sec + ".inertial_number_i0");
  r.d = prm.real(sec + ".grain_diameter");
  if (!(r.d > 0))
    throw core::InputError(file, sec + ".grain_diameter",
                           "the mu(I) rheology needs the grain diameter d > 0 of its inertial "
                           "number I = gamma_dot d / sqrt(p / rho_s)");
  r.rho_s = prm.real(sec + ".grain_density");
  return r;
}

SoilMaterial read_material(const core::Parameters& prm, const std::string& name,
                           const std::string& sec) {
  const std::string& file = prm.source_file();
  materials::Strength st = read_strength(prm, sec);
  // The trigger "strength divided by F": c' and tan(phi') of peak and residual strength, with
  // the dilation angle kept no larger than the reduced friction angle.
  const double F = prm.real("sph.soil.strength_factor");
  if (F != 1) {
    st.c0 /= F;
    st.cr /= F;
    st.phi0 = std::atan(std::tan(st.phi0) / F);
    st.phir = std::atan(std::tan(st.phir) / F);
    st.psi = std::min(st.psi, st.phi0);
  }
  const double rho0 = prm.real(sec + ".density");
  SoilMaterial m{
      name,
      sec,
      rho0,
      SoilLaw(read_model(prm, sec),
              materials::Elasticity{prm.real(sec + ".youngs_modulus"),
                                    prm.real(sec + ".poisson_ratio")},
              st, read_match(prm, sec), read_rheology(prm, sec, read_model(prm, sec), st, F)),
      prm.real(sec + ".k0"),
      std::tan(prm.real(sec + ".wall_friction_angle") * degree),
      0,
      prm.real(sec + ".hydraulic_conductivity"),
      false,
      materials::Retention{},
      0.4};
  if (m.law.model() != SoilLaw::Model::elastic) {
    if (st.psi > st.phi0 + 1e-12)
      throw core::InputError(file, sec + ".dilation_angle",
                             "must not exceed the friction angle phi'_0");
    if (st.softening != materials::SofteningLaw::none && (st.cr > st.c0 || st.phir > st.phi0))
      throw core::InputError(file, sec + ".residual_friction_angle",
                             "residual strength (c'_r, phi'_r) must not exceed the peak (c'_0, "
                             "phi'_0)");
  }
  if (m.law.model() == SoilLaw::Model::mohr_coulomb && st.tension_cutoff >= 0)
    throw core::InputError(file, sec + ".tension_cutoff",
                           "the Mohr-Coulomb law has no separate cut-off: its tensile limit is the "
                           "apex c' cot(phi'); leave the key at -1 or use model = drucker_prager");
  m.c_p = m.law.elasticity().p_wave_speed(rho0);
  if (m.k0 == 0) m.k0 = m.law.elasticity().k0();
  m.porosity = prm.real(sec + ".porosity");
  if (const double k_v = prm.real(sec + ".vertical_hydraulic_conductivity"); k_v > 0) {
    m.anisotropy = k_v / m.k_h;
    if (!(m.anisotropy >= AnisotropicWeight::smallest_ratio &&
          m.anisotropy <= AnisotropicWeight::largest_ratio))
      throw core::InputError(
          file, sec + ".vertical_hydraulic_conductivity",
          "k_v / k_h = " + std::to_string(m.anisotropy) + " lies outside [0.01, 100]");
  }
  m.kozeny_carman = prm.boolean(sec + ".kozeny_carman");
  m.unsaturated = read_retention(prm, sec, m.retention);
  return m;
}

/// The pore pressure rule of sph.soil.pore_pressure (not none).
SoilModule::PorePressure pore_rule(const std::string& mode) {
  return mode == "dissipating"     ? SoilModule::PorePressure::dissipating
         : mode == "undrained"     ? SoilModule::PorePressure::undrained
         : mode == "consolidating" ? SoilModule::PorePressure::consolidating
                                   : SoilModule::PorePressure::carried;
}

}  // namespace

void SoilModule::declare_parameters(core::ParameterSchema& s) {
  s.add_real(section, "density", 2000, 1, 1e5, "kg/m3", "initial density rho_0 of the soil");
  s.add_real(section, "youngs_modulus", 1e7, 1, 1e12, "Pa", "Young's modulus E");
  s.add_real(section, "poisson_ratio", 0.3, 0, 0.499, "-", "Poisson's ratio nu");
  s.add_selection(section, "model", "drucker_prager", "elastic|drucker_prager|mohr_coulomb",
                  "constitutive law: linear elastic, Drucker-Prager elasto-plastic "
                  "(materials/drucker_prager.h, matched by dp_match), or Mohr-Coulomb "
                  "elasto-plastic (materials/mohr_coulomb.h, the FEM stage's law; no "
                  "tension_cutoff: its apex is the tensile limit)");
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
  s.add_selection(section, "rheology", "rate_independent", "rate_independent|mu_i",
                  "friction of the flowing soil: rate_independent (the cone of friction_angle at "
                  "any rate), or mu_i, the mu(I) rheology of dense granular flow (Jop, Forterre "
                  "& Pouliquen 2006) as a rate-dependent Drucker-Prager cone (materials/"
                  "drucker_prager.h): mu(I) = mu_s + (mu_2 - mu_s) I / (I_0 + I) with the "
                  "inertial number I = gamma_p_dot d / sqrt(p / rho_s) of the plastic flow, "
                  "mu_s the cone of friction_angle and mu_2 that of limiting_friction_angle "
                  "under dp_match; model = drucker_prager only");
  s.add_real(section, "limiting_friction_angle", 0, 0, 89, "deg",
             "limiting friction angle phi'_2 of the mu(I) rheology at large I (> phi'_0)");
  s.add_real(section, "inertial_number_i0", 0.279, 1e-6, 10, "-",
             "I_0 of the mu(I) rheology (0.279 for glass beads, Jop et al. 2005)");
  s.add_real(section, "grain_diameter", 0, 0, 1, "m",
             "grain diameter d of the mu(I) rheology's inertial number");
  s.add_real(section, "grain_density", 2650, 1, 1e5, "kg/m3",
             "grain (solid) density rho_s of the mu(I) rheology's inertial number");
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
  s.add_selection(section, "wall_condition", "no_slip", "free_slip|no_slip|rough|friction",
                  "soil-wall condition: free_slip (a plane of symmetry: the wall particles lend "
                  "the soil velocity at their mirror images with the normal part reversed, and "
                  "no tangential wall force), no_slip (walls at rest in the velocity gradient), "
                  "rough (no_slip, and a particle sliding along the wall meets at least the "
                  "Mohr-Coulomb strength of its material, c' + tan(phi') sigma_n, on the wall's "
                  "normal reaction), "
                  "friction (free_slip plus Coulomb friction: tangential traction <= tan(delta) "
                  "times the normal one)");
  s.add_real(section, "wall_friction_angle", 20, 0, 89, "deg",
             "basal friction angle delta of wall_condition = friction");
  s.add_real(section, "wall_friction_time", 0, 0, 10, "s",
             "relaxation time t_N of the normal force the friction of wall_condition = friction "
             "takes: dN~/dt = (N - N~) / t_N (a Prakash-Clifton regularisation; 0: the "
             "instantaneous normal force, plain Coulomb). Elastic bodies without damping slide "
             "unstably under plain Coulomb friction; a t_N of several periods of their "
             "lowest modes keeps the friction off them");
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
  s.add_bool(section, "separation", false,
             "grains that separate come back into contact before they carry stress again: the "
             "volumetric strain of tension and apex returns (a cohesionless soil pulled apart) is "
             "kept as an opening that a later compression closes first, at the stress the "
             "return left, instead of loading the skeleton at once from a looser packing");
  s.add_selection(section, "pore_pressure", "carried",
                  "carried|dissipating|undrained|consolidating|none",
                  "pore pressure u of the particle file (dataset pore_pressure, the FEM state's, "
                  "compression positive) with initial_stress = file: carried keeps each "
                  "particle's u; dissipating lets it decay as exp(-t / pore_pressure_time), the "
                  "load passing to the skeleton as it deforms; undrained changes it with the "
                  "volume, du = -K_f d(eps_v) with K_f = pore_fluid_bulk_modulus, where u > 0 "
                  "and never below 0 (air enters pores that open further; u <= 0, a suction, "
                  "stays), so that it follows the total stress where the body moves, as "
                  "trapped pore water does; consolidating adds the Darcy flow of the pore "
                  "water (Biot's mixture with incompressible grains: du/dt = K_f (-tr D + "
                  "div(k / gamma_w grad(u - rho_w g . x))), k = hydraulic_conductivity of each "
                  "material, gamma_w = rho_w |g|), the walls impermeable and the free surface "
                  "drained at u = 0 (drained_surface), in explicit sub-steps of the step as its "
                  "stability needs; the momentum then takes the total "
                  "stress sigma' - u I and the strength the effective stress; none drops it. A "
                  "file without pore pressure (or all zero) is a dry soil whatever this says");
  s.add_bool(section, "pore_pressure_trigger", true,
             "failure trigger: with a particle file that holds pore_pressure_trigger (the pore "
             "pressure of the FEM stage's second seepage, fem.seepage.trigger_boundaries), the "
             "runout starts with it in place of pore_pressure. The total stress is kept, so the "
             "effective stress falls by the rise of u (sigma' + (u_trigger - u) I); false: the "
             "initial pore pressure");
  s.add_real(section, "pore_pressure_time", 0, 0, 1e12, "s",
             "e-folding time tau of pore_pressure = dissipating");
  s.add_real(section, "pore_fluid_bulk_modulus", 0, 0, 1e12, "Pa",
             "bulk modulus K_f of the pore fluid in the volume of the mixture, K_w / n for "
             "saturated pores (5.5e9 Pa for water at n = 0.4), of pore_pressure = undrained; a "
             "smaller value well above the skeleton's bulk modulus K keeps the response "
             "undrained (Skempton's B = K_f / (K_f + K)) at a larger time step: the P-wave "
             "speed is sqrt((K + 4G/3 + K_f) / rho)");
  s.add_real(section, "hydraulic_conductivity", 1e-5, 1e-15, 1, "m/s",
             "hydraulic conductivity k of the saturated soil, Darcy's q = -k grad(h) with the "
             "piezometric head h = u / gamma_w + z (pore_pressure = consolidating); between two "
             "materials the harmonic mean");
  s.add_real(section, "vertical_hydraulic_conductivity", 0, 0, 1, "m/s",
             "k_v, the saturated conductivity along gravity (pore_pressure = consolidating): "
             "hydraulic_conductivity is then k_h, across it (a layered fill, a waste body "
             "placed in lifts), K = k_h (I + (k_v / k_h - 1) g^ g^T), k_v / k_h within [0.01, "
             "100]; between two materials the harmonic mean of each; 0: k_v = k_h");
  declare_retention(s, section,
                    "pore water of an unsaturated soil (pore_pressure = consolidating): none (a "
                    "pore at u <= 0 holds air, takes no flow and keeps its u); van_genuchten or "
                    "gardner (materials/retention.h, the FEM stage's laws): the saturation S(psi) "
                    "and relative conductivity k_rel(psi) at the pressure head psi = u / gamma_w, "
                    "the flow advancing the water content n S + u / K_f (Richards' equation with "
                    "the volume change of the skeleton), and Bishop's effective stress sigma' = "
                    "sigma + S u I");
  s.add_real(section, "porosity", 0.4, 1e-3, 0.999, "-",
             "porosity n_0 of the initial state: the water content n S of a soil with a "
             "retention law, and the reference of kozeny_carman");
  s.add_bool(section, "kozeny_carman", false,
             "pore_pressure = consolidating: the conductivity follows the porosity of each "
             "particle's current volume, n = 1 - (1 - n_0) rho / rho_0 (incompressible grains), "
             "by Kozeny-Carman, k = k_0 [n^3 / (1 - n)^2] / [n_0^3 / (1 - n_0)^2]: a dilating "
             "shear band drains faster, a compacting layer slower");
  s.add_real(section, "rainfall", 0, 0, 1, "m/s",
             "pore_pressure = consolidating with a retention law in every material: the "
             "infiltration rate r of rain on the free surface (falling along gravity: a "
             "surface inclined at beta takes r cos(beta) per unit area, one that faces down "
             "none), taken in by the particles under the surface; where such a particle is "
             "saturated (u >= u_s) the surface drains at u_s instead if drained_surface "
             "(ponding: the rain the soil cannot take runs off)");
  s.add_text(section, "drained_walls", "",
             "pore_pressure = consolidating: walls that drain at a total head, 'x0, y0, x1, y1: "
             "head H; ...' (3D: x0, y0, z0, x1, y1, z1): a wall particle whose point on the wall "
             "surface (midway to its mirror image) lies in the box holds the total head H [m] "
             "there, u = gamma_w (H - z) (a drainage blanket, a toe drain, a reservoir face); "
             "the other walls are impermeable. H may be a time series 'H0 @ t0, H1 @ t1, ...' "
             "[s], linear between its points (two at one time make a step): a reservoir drawn "
             "down or raised");
  s.add_text(section, "water_table", "",
             "elevation [m] of the water table of the K0 state (initial_stress = k0, a "
             "pore_pressure rule other than none): below it u = rho_w g (z_w - z) and the K0 "
             "applies to the effective stress, sigma'_v = sigma_v + u with sigma_v the weight of "
             "the (saturated) soil above; above it u = 0, or with a retention law the "
             "hydrostatic suction u = -rho_w g (z - z_w) and sigma'_v = sigma_v + S u; empty: "
             "no water table (dry, or the "
             "pore pressure of a particle file)");
  s.add_real(section, "pore_fluid_density", 1000, 1, 1e5, "kg/m3",
             "density rho_w of the pore water (the hydrostatic gradient rho_w g of "
             "pore_pressure = consolidating)");
  s.add_bool(section, "drained_surface", true,
             "pore_pressure = consolidating: the free surface of the body drains at u = 0 (the "
             "pore pressure beyond it continued linearly through 0 at the surface, whose depth "
             "below each particle comes from the particle's Shepard sum); false: it is "
             "impermeable, as the walls always are");
  s.add_real(section, "surface_pore_pressure", 0, 0, 1e9, "Pa",
             "pore_pressure = consolidating with drained_surface: the pore pressure u_s the "
             "drained surface holds instead of 0 (the pore pressure beyond it continued "
             "linearly through u_s): a pond of depth h over the surface holds rho_w g h, with "
             "surface_pressure the same for its weight");
  s.add_real(section, "surface_pressure", 0, 0, 1e9, "Pa",
             "a uniform load q on the free surface of the soil body (a surcharge: the total "
             "normal stress there is -q), applied from t = 0; the walls carry it");
  s.add_real(section, "strength_factor", 1, 0.1, 100, "-",
             "strength reduction factor F applied at t = 0 to every material (a failure "
             "trigger): c' / F and tan(phi') / F for peak and residual strength, the dilation "
             "angle capped at the reduced friction angle");
  s.add_selection(section, "residual_zone", "none", "none|all|plastic|saturated",
                  "failure trigger: the particles that start at their residual strength, fully "
                  "softened (their accumulated plastic strain set to the end of the softening: "
                  "softening_strain for linear, 30 times it for exponential), among the "
                  "materials with softening (the others keep their strength): none; all; plastic "
                  "(those whose FEM cell yielded: plastic_strain > 0 in the particle file); "
                  "saturated (those with a pore pressure u > 0 in the particle file, below the "
                  "phreatic surface: a liquefied fill)");
  s.add_text(section, "materials", "",
             "names of the soil materials of the body (comma list: waste, cover, ...); each has "
             "a section sph.soil.NAME with the law keys (density to wall_friction_angle), which "
             "default to the values given in sph.soil; a particle's material index is the "
             "position of its name in this list (0 first); empty: one material, the keys of "
             "sph.soil");
  s.add_named_sections("sph.soil.materials", section, material_keys);
}

void SoilModule::check_pore_pressure_keys(const core::Parameters& prm) {
  if (prm.text("sph.soil.pore_pressure") == "dissipating" &&
      prm.real("sph.soil.pore_pressure_time") <= 0)
    throw core::InputError(prm.source_file(), "sph.soil.pore_pressure_time",
                           "pore_pressure = dissipating needs its e-folding time (> 0 s)");
  const std::string mode = prm.text("sph.soil.pore_pressure");
  if ((mode == "undrained" || mode == "consolidating") &&
      prm.real("sph.soil.pore_fluid_bulk_modulus") <= 0)
    throw core::InputError(prm.source_file(), "sph.soil.pore_fluid_bulk_modulus",
                           "pore_pressure = " + mode +
                               " needs the pore fluid's bulk modulus (> 0 Pa)");
}

std::vector<std::pair<std::string, double>> SoilModule::material_densities(
    const core::Parameters& prm) {
  std::vector<std::pair<std::string, double>> out;
  for (const auto& [name, sec] : material_sections(prm))
    out.emplace_back(name, prm.real(sec + ".density"));
  return out;
}

SoilModule::SoilModule(const core::Parameters& prm, const Environment& env)
    : env_(env), source_file_(prm.source_file()), strength_factor_(prm.real("sph.soil.strength_factor")) {
  const std::string& file = source_file_;
  c_p_ = 0;
  for (const auto& [name, sec] : material_sections(prm)) {
    materials_.push_back(read_material(prm, name, sec));
    c_p_ = std::max(c_p_, materials_.back().c_p);
  }
  const std::string zone = prm.text("sph.soil.residual_zone");
  residual_zone_ = zone == "all"         ? ResidualZone::all
                   : zone == "plastic"   ? ResidualZone::plastic
                   : zone == "saturated" ? ResidualZone::saturated
                                         : ResidualZone::none;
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
    const std::string mode = prm.text("sph.soil.pore_pressure");
    trigger_ = mode != "none" && prm.boolean("sph.soil.pore_pressure_trigger") &&
               in.has("pore_pressure_trigger");
    if (trigger_ && !in.has("pore_pressure"))
      throw core::InputError(initial_stress_file_, "pore_pressure",
                             "the file holds pore_pressure_trigger but not the initial "
                             "pore_pressure it replaces");
    if (mode != "none" && in.has("pore_pressure")) {
      std::vector<std::string> datasets = {"pore_pressure"};
      if (trigger_) datasets.push_back("pore_pressure_trigger");
      for (const std::string& name : datasets) {
        for (double u : in.read_real(name)) {
          if (!std::isfinite(u))
            throw core::InputError(initial_stress_file_, name, "holds a non-finite value");
          pore_largest_ = std::max(pore_largest_, std::abs(u));
        }
      }
      if (pore_largest_ > 0) pore_ = pore_rule(mode);
    }
  }
  const std::string table = prm.text("sph.soil.water_table");
  if (!table.empty()) {
    // A saturated box source: the pore pressure of a water table, the K0 state effective.
    char* end = nullptr;
    water_table_ = std::strtod(table.c_str(), &end);
    if (end == table.c_str() || *end != '\0' || !std::isfinite(water_table_))
      throw core::InputError(file, "sph.soil.water_table",
                             "'" + table + "' is not an elevation [m] (empty: no water table)");
    if (initial_stress_ != InitialStress::k0)
      throw core::InputError(file, "sph.soil.water_table",
                             "a water table sets the pore pressure of the K0 state: it needs "
                             "sph.soil.initial_stress = k0 (a particle file brings its own)");
    const std::string mode = prm.text("sph.soil.pore_pressure");
    if (mode == "none")
      throw core::InputError(file, "sph.soil.water_table",
                             "a water table with sph.soil.pore_pressure = none would be dropped");
    has_water_table_ = true;
    pore_ = pore_rule(mode);
  }
  pore_time_ = prm.real("sph.soil.pore_pressure_time");
  check_pore_pressure_keys(prm);
  rho_w_ = prm.real("sph.soil.pore_fluid_density");
  drained_surface_ = prm.boolean("sph.soil.drained_surface");
  surface_pressure_ = prm.real("sph.soil.surface_pressure");
  surface_pore_pressure_ = prm.real("sph.soil.surface_pore_pressure");
  if (surface_pore_pressure_ > 0 && !(pore_ == PorePressure::consolidating && drained_surface_))
    throw core::InputError(file, "sph.soil.surface_pore_pressure",
                           "a pore pressure on the drained surface needs pore_pressure = "
                           "consolidating and drained_surface = true");
  {
    double g2 = 0;
    for (double g : env_.gravity) g2 += g * g;
    gamma_w_ = g2 > 0 ? rho_w_ * std::sqrt(g2) : rho_w_;
  }
  for (const SoilMaterial& m : materials_) {
    unsaturated_ = unsaturated_ || m.unsaturated;
    kozeny_carman_ = kozeny_carman_ || m.kozeny_carman;
    anisotropic_ = anisotropic_ || m.anisotropy != 1.0;
  }
  anisotropic_ = anisotropic_ && pore_ == PorePressure::consolidating;
  unsaturated_ =
      unsaturated_ && (pore_ == PorePressure::undrained || pore_ == PorePressure::consolidating);
  rainfall_ = prm.real("sph.soil.rainfall");
  if (rainfall_ > 0) {
    if (prm.text("sph.soil.pore_pressure") != "consolidating")
      throw core::InputError(file, "sph.soil.rainfall",
                             "rain enters the soil through the flow of its pore water: it needs "
                             "pore_pressure = consolidating");
    for (const SoilMaterial& m : materials_)
      if (!m.unsaturated)
        throw core::InputError(file, m.section + ".retention",
                               "rainfall needs the retention law of every material (material " +
                                   m.name + " has none): the rain enters unsaturated pores");
  }
  read_drained_walls(prm);
  if (pore_ == PorePressure::consolidating) calibrate_drained_surface();
  k_f_ = prm.real("sph.soil.pore_fluid_bulk_modulus");
  if (pore_ == PorePressure::undrained || pore_ == PorePressure::consolidating) {
    // The pore fluid stiffens the mixture's volume: it adds K_f to the P-wave modulus.
    c_p_ = 0;
    for (SoilMaterial& m : materials_) {
      m.c_p = std::sqrt(m.c_p * m.c_p + k_f_ / m.rho0);
      c_p_ = std::max(c_p_, m.c_p);
    }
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
  rough_ = wall == "rough";
  friction_time_ = prm.real("sph.soil.wall_friction_time");
  if (friction_time_ > 0 && wall_ != Wall::friction)
    throw core::InputError(file, "sph.soil.wall_friction_time",
                           "a relaxation time of the friction's normal force needs "
                           "sph.soil.wall_condition = friction");
  separation_ = prm.boolean("sph.soil.separation");
  if (pore_ != PorePressure::none && (wall_ == Wall::friction || rough_))
    throw core::InputError(file, "sph.soil.wall_condition",
                           "the friction and rough walls take the total normal stress, so with the "
                           "pore pressure of " + initial_stress_file_ + " (up to " +
                               std::to_string(pore_largest_) +
                               " Pa) they would hold too much: use no_slip or free_slip, or "
                               "sph.soil.pore_pressure = none");
  if (surface_pressure_ > 0 && (wall_ == Wall::friction || rough_))
    throw core::InputError(file, "sph.soil.surface_pressure",
                           "the friction and rough walls take their normal reaction from the "
                           "stress sum alone, without the surface load; use no_slip or free_slip "
                           "with a surface pressure");
  xi_l_ = prm.real("sph.soil.local_damping");
  c_d_ = prm.real("sph.soil.viscous_damping");
}

std::vector<Field> SoilModule::fields() const {
  std::vector<Field> f{Field::pressure,          Field::acceleration,
                       Field::density_rate,      Field::stress,
                       Field::plastic_strain,    Field::volumetric_plastic_strain,
                       Field::velocity_gradient, Field::wall_mirror};
  // The runout is measured against where each particle started (sph/runout.h).
  f.push_back(Field::initial_position);
  if (kernel_correction_) f.push_back(Field::kernel_correction);
  if (separation_) f.push_back(Field::separation_strain);
  if (pore_ != PorePressure::none) f.push_back(Field::pore_pressure);
  if (artificial_stress_) f.push_back(Field::artificial_stress);
  if (wall_ != Wall::no_slip) {
    f.push_back(Field::wall_image);
    f.push_back(Field::wall_velocity);
    if (wall_ == Wall::friction) f.push_back(Field::wall_normal_force);
  } else if (pore_ == PorePressure::consolidating) {
    f.push_back(Field::wall_image);  // the walls lend phi at their images (soil_pore_flow.cc)
  }
  return f;
}

void SoilModule::initialize(ParticleSet& ps) {
  const std::size_t n = ps.size();
  double* s = ps.data(Field::stress);
  const std::int32_t* material = ps.material();
  double* rho = ps.data(Field::density);
  for (std::size_t i = 0; i < n; ++i) {
    rho[i] = materials_[material[i]].rho0;
    for (int c = 0; c < 6; ++c) s[6 * i + c] = 0;
  }
  if (initial_stress_ == InitialStress::k0) set_k0_stress(ps);
  if (initial_stress_ == InitialStress::file) read_initial_stress(ps);
  if (has_water_table_) set_water_table(ps);
  warn_inadmissible_initial_stress(ps);
  if (pore_ != PorePressure::none) {
    // The file's stress is effective: the particles carry the total stress sigma' - chi u I.
    if (!has_water_table_) read_pore_pressure(ps);
    const double* u = ps.data(Field::pore_pressure);
    for (std::size_t i = 0; i < n; ++i) {
      const double chi_u = bishop_chi(materials_[material[i]], u[i]) * u[i];
      for (int c = 0; c < 3; ++c) s[6 * i + c] -= chi_u;
    }
    if (trigger_) start_with_trigger_pore_pressure(ps);
    std::ostringstream m;
    m << "sph.soil: the pore pressure of "
      << (has_water_table_
              ? "the water table at z = " + (std::ostringstream() << water_table_).str() +
                    " m (sph.soil.water_table)"
              : initial_stress_file_)
      << " (up to " << pore_largest_ << " Pa) is "
      << (pore_ == PorePressure::carried     ? std::string("carried with the particles")
          : pore_ == PorePressure::undrained ? "undrained, changing with the volume at K_f = " +
                                                   (std::ostringstream() << k_f_).str() + " Pa"
          : pore_ == PorePressure::consolidating
              ? "consolidating: changing with the volume at K_f = " +
                    (std::ostringstream() << k_f_).str() +
                    " Pa and with the Darcy flow of the pore water (walls " +
                    (drained_walls_.empty()
                         ? std::string("impermeable")
                         : "impermeable but in " + std::to_string(drained_walls_.size()) +
                               (drained_walls_.size() == 1 ? " box" : " boxes") +
                               " drained at a head (drained_walls)") +
                    ", the free surface " +
                    (!drained_surface_ ? std::string("impermeable")
                     : surface_pore_pressure_ > 0
                         ? "drained at u_s = " +
                               (std::ostringstream() << surface_pore_pressure_).str() + " Pa"
                         : std::string("drained")) +
                    (unsaturated_ ? std::string(" where saturated, closed to air where not") : "") +
                    (rainfall_ > 0
                         ? ", rain of " + (std::ostringstream() << rainfall_).str() + " m/s on it"
                         : std::string()) +
                    (unsaturated_ ? "; unsaturated with the retention laws of the materials" : "") +
                    ")"
              : "dissipating as exp(-t / " + std::to_string(pore_time_) + " s)")
      << " (sph.soil.pore_pressure): the momentum takes the total stress sigma' - "
      << (unsaturated_ ? "chi u I (Bishop, chi = S)" : "u I")
      << ", the strength the effective stress";
    core::Log::info(m.str());
  }
  soften_residual_zone(ps);
  for (std::size_t i = 0; i < n; ++i)
    ps.data(Field::pressure)[i] = -(s[6 * i] + s[6 * i + 1] + s[6 * i + 2]) / 3.0;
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
  double* gap = separation_ ? ps.data(Field::separation_strain) : nullptr;
  double* u = pore_ != PorePressure::none ? ps.data(Field::pore_pressure) : nullptr;
  const double decay = pore_ == PorePressure::dissipating ? std::exp(-dt / pore_time_) : 1.0;
  const bool undrained = pore_ == PorePressure::undrained || pore_ == PorePressure::consolidating;
  const double k_f = k_f_;
  const bool unsaturated = unsaturated_;
  const std::int32_t* kind = ps.kind();
  const std::int32_t* material = ps.material();
  const SoilMaterial* table = materials_.data();
  long plastic = 0;
#pragma omp parallel for schedule(static) reduction(+ : plastic)
  for (std::size_t i = 0; i < n; ++i) {
    if (kind[i] != Kind::fluid) continue;
    rho[i] += dt * drho[i];
    materials::Tensor2 L = materials::Tensor2::Zero();
    for (int a = 0; a < dim; ++a)
      for (int b = 0; b < dim; ++b) L(a, b) = G[9 * i + 3 * a + b];
    materials::Tensor2 d_eps = 0.5 * dt * (L + L.transpose());
    if (gap && gap[i] > 0) {
      // A compression first closes the opening left by earlier tension returns: that part of
      // the volumetric strain increment (in the plane of the model in 2D) loads nothing.
      const double tr = d_eps.trace();
      if (tr < 0) {
        const double closing = std::min(gap[i], -tr);
        gap[i] -= closing;
        for (int a = 0; a < dim; ++a) d_eps(a, a) += closing / dim;
      }
    }
    const materials::Tensor2 d_spin = 0.5 * dt * (L - L.transpose());
    const double d_volume = dt * L.trace();  // the pores', whatever the skeleton's gap takes
    materials::PlasticState state;
    const double* si = s + 6 * i;
    state.stress << si[0], si[3], si[5], si[3], si[1], si[4], si[5], si[4], si[2];
    // With pore pressure the particle holds the total stress; the law takes the effective one.
    const double u_old = u ? u[i] : 0.0;
    // Undrained: a saturated particle's u follows its volume down to 0, where its pores take in
    // air; an unsaturated one (u <= 0, the suction of the mapped state) keeps it, its pores'
    // air taking the volume change.
    const SoilMaterial& mat = table[material[i]];
    double u_new = !undrained    ? u_old * decay
                   : u_old > 0.0 ? std::max(0.0, u_old - k_f * d_volume)
                                 : u_old;
    double chi_old = 1, chi_new = 1;
    if (u && mat.unsaturated) {
      // Bishop: sigma' = sigma + S u I. Undrained, the water content takes the pores' volume
      // change in the share S the water fills, d theta = -S d_volume, the air the rest.
      chi_old = chi_new = bishop_chi(mat, u_old);
      if (unsaturated && d_volume != 0) {
        u_new = pore_pressure_at(mat, water_content(mat, u_old) - chi_old * d_volume, u_old);
        chi_new = bishop_chi(mat, u_new);
      }
    }
    if (u)
      for (int a = 0; a < 3; ++a) state.stress(a, a) += chi_old * u_old;
    state.eps_p = eps_p[i];
    state.eps_pv = eps_pv[i];
    const materials::Regime regime = table[material[i]].law.advance(state, d_eps, d_spin, dt);
    if (regime != materials::Regime::elastic) ++plastic;
    if (gap && (regime == materials::Regime::apex || regime == materials::Regime::tension))
      gap[i] += std::max(0.0, state.eps_pv - eps_pv[i]);
    double* so = s + 6 * i;
    const auto& t = state.stress;
    so[0] = t(0, 0), so[1] = t(1, 1), so[2] = t(2, 2);
    so[3] = 0.5 * (t(0, 1) + t(1, 0));
    so[4] = dim == 3 ? 0.5 * (t(1, 2) + t(2, 1)) : 0.0;
    so[5] = dim == 3 ? 0.5 * (t(0, 2) + t(2, 0)) : 0.0;
    if (u) {
      for (int c = 0; c < 3; ++c) so[c] -= chi_new * u_new;
      u[i] = u_new;
    }
    eps_p[i] = state.eps_p;
    eps_pv[i] = state.eps_pv;
  }
  plastic_updates_ = std::max(plastic_updates_, plastic);
  if (pore_ == PorePressure::consolidating) advance_pore_flow(ps, dt);
}

std::size_t SoilModule::bytes() const {
  return has_artificial_stress_.capacity() + has_image_.capacity() + wall_inside_.capacity() +
         free_water_on_.capacity() + flow_offset_.capacity() * sizeof(std::size_t) +
         (pair_record_.capacity() + volume_.capacity() + surcharge_acc_.capacity() +
          pore_rate_.capacity() + wall_phi_.capacity() + flow_coef_.capacity() +
          flow_diag_.capacity() + flow_const_.capacity() + wall_friction_.capacity() +
          wall_share_.capacity() + free_water_p_.capacity()) *
             sizeof(double);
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

}  // namespace geohazard::sph
