// The SPH soil module's resolved settings for run.json: its materials and the pore pressure
// rule with what the scene uses of it.
#include <cmath>

#include "sph/soil.h"

namespace geohazard::sph {

namespace {
constexpr double degree = M_PI / 180.0;

const char* match_name(materials::DruckerPragerMatch m) {
  switch (m) {
    case materials::DruckerPragerMatch::outer:
      return "outer";
    case materials::DruckerPragerMatch::inner:
      return "inner";
    default:
      return "plane_strain";
  }
}

nlohmann::json material_report(const SoilMaterial& m) {
  const auto& el = m.law.elasticity();
  nlohmann::json law = {
      {"model", SoilLaw::name(m.law.model())},
      {"youngs_modulus [Pa]", el.E},
      {"poisson_ratio", el.nu}};
  if (m.law.model() != SoilLaw::Model::elastic) {
    const auto& st = m.law.strength();
    law["cohesion c'_0 [Pa]"] = st.c0;
    law["friction_angle phi'_0 [deg]"] = st.phi0 / degree;
    law["dilation_angle psi [deg]"] = st.psi / degree;
    law["residual_cohesion c'_r [Pa]"] = st.cr;
    law["residual_friction_angle phi'_r [deg]"] = st.phir / degree;
    law["softening"] = st.softening == materials::SofteningLaw::linear        ? "linear"
                       : st.softening == materials::SofteningLaw::exponential ? "exponential"
                                                                              : "none";
    law["softening_strain"] = st.eps_r;
  }
  if (m.law.model() == SoilLaw::Model::drucker_prager) {
    const auto& dp = m.law.drucker_prager();
    law["dp_match"] = match_name(dp.match());
    law["tension_cutoff [Pa]"] = dp.strength().tension_cutoff;
    law["alpha_phi"] = dp.alpha_phi(0);
    law["k_c [Pa]"] = dp.k_c(0);
    if (const auto& r = dp.rheology(); r.active())
      law["rheology"] = {{"name", "mu_i"},
                         {"mu_s = 3 alpha_phi [-]", 3 * dp.alpha_phi(0)},
                         {"mu_2 = 3 alpha(phi'_2) [-]", dp.mu_limit()},
                         {"limiting_friction_angle phi'_2 [deg]", std::atan(r.tan_phi2) / degree},
                         {"inertial_number_i0 [-]", r.i0},
                         {"grain_diameter d [m]", r.d},
                         {"grain_density rho_s [kg/m3]", r.rho_s}};
    else
      law["rheology"] = "rate_independent";
  }
  return {{"name", m.name},
          {"density [kg/m3]", m.rho0},
          {"law", law},
          {"p-wave speed c_p [m/s]", m.c_p},
          {"k0", m.k0},
          {"wall_friction_angle [deg]", std::atan(m.tan_delta) / degree}};
}
}  // namespace

nlohmann::json SoilModule::report() const {
  nlohmann::json out = material_report(materials_.front());
  out.erase("name");
  if (materials_.size() > 1) {
    out = nlohmann::json::object();
    nlohmann::json list = nlohmann::json::array();
    for (const auto& m : materials_) list.push_back(material_report(m));
    out["materials"] = list;
  }
  out.update({{"initial_stress", initial_stress_ == InitialStress::k0     ? "k0"
                                 : initial_stress_ == InitialStress::zero ? "zero"
                                                                          : "file"},
              {"initial_stress_file", initial_stress_file_},
              {"strength_factor F (the law's strength is reduced by it)", strength_factor_},
              {"alpha_pi", alpha_pi_},
              {"beta_pi", beta_pi_},
              {"artificial_stress", artificial_stress_},
              {"artificial_stress_epsilon", as_epsilon_},
              {"artificial_stress_eta", as_eta_},
              {"kernel_correction", kernel_correction_},
              {"separation", separation_},
              {"pore_pressure", pore_ == PorePressure::carried       ? "carried"
                                : pore_ == PorePressure::dissipating ? "dissipating"
                                : pore_ == PorePressure::undrained   ? "undrained"
                                : pore_ == PorePressure::consolidating ? "consolidating"
                                                                     : "none (dry)"},
              {"wall_condition", wall_ == Wall::free_slip ? "free_slip"
                                 : wall_ == Wall::no_slip ? (rough_ ? "rough" : "no_slip")
                                                          : "friction"},
              {"local_damping xi_l", xi_l_},
              {"viscous_damping C_d [1/s]", c_d_},
              {"most plastic updates in one step", plastic_updates_},
              {"particles started at their residual strength (residual_zone)",
               residual_particles_}});
  if (pore_ != PorePressure::none) out["largest initial pore pressure [Pa]"] = pore_largest_;
  if (pore_ == PorePressure::dissipating) out["pore_pressure_time tau [s]"] = pore_time_;
  if (pore_ == PorePressure::undrained || pore_ == PorePressure::consolidating)
    out["pore_fluid_bulk_modulus K_f [Pa]"] = k_f_;
  if (pore_ == PorePressure::consolidating) {
    nlohmann::json k = nlohmann::json::array();
    for (const auto& m : materials_) k.push_back(m.k_h);
    out["hydraulic_conductivity k [m/s], by material"] = k;
    if (anisotropic_) {
      nlohmann::json kv = nlohmann::json::array();
      for (const auto& m : materials_) kv.push_back(m.k_h * m.anisotropy);
      out["vertical_hydraulic_conductivity k_v [m/s], by material (k = k_h)"] = kv;
    }
    out["pore_fluid_density rho_w [kg/m3]"] = rho_w_;
    out["drained_surface"] = drained_surface_;
    if (surface_pore_pressure_ > 0) out["surface_pore_pressure [Pa]"] = surface_pore_pressure_;
    if (unsaturated_) {
      nlohmann::json laws = nlohmann::json::object();
      for (const auto& m : materials_) {
        if (!m.unsaturated) {
          laws[m.name] = "none";
          continue;
        }
        const materials::Retention& r = m.retention;
        laws[m.name] = {
            {"retention", r.law == materials::RetentionLaw::gardner ? "gardner" : "van_genuchten"},
            {"porosity n", m.porosity},
            {"g_a [1/m]", r.g_a},
            {"g_n", r.g_n},
            {"g_l", r.g_l},
            {"residual_saturation", r.s_res},
            {"k_rel_min", r.k_rel_min}};
      }
      out["retention, by material (Bishop's chi = S)"] = laws;
    }
    if (kozeny_carman_) {
      nlohmann::json kc = nlohmann::json::object();
      for (const auto& m : materials_)
        kc[m.name] = m.kozeny_carman ? nlohmann::json({{"porosity n_0", m.porosity}})
                                     : nlohmann::json("off");
      out["kozeny_carman, by material"] = kc;
    }
    const bool plane = env_.dim == 2;
    const char* volume = plane ? " [m3/m]" : " [m3]";
    const char* rate = plane ? " at the end [m2/s]" : " at the end [m3/s]";
    if (rainfall_ > 0) {
      out["rainfall r [m/s]"] = rainfall_;
      out[std::string("rain taken in") + volume] = rain_taken_;
    }
    if (!drained_walls_.empty()) {
      nlohmann::json walls = nlohmann::json::array();
      double total_out = 0, total_rate = 0;
      for (std::size_t box = 0; box < drained_walls_.size(); ++box) {
        const WallBox& w = drained_walls_[box];
        nlohmann::json lo = nlohmann::json::array(), hi = nlohmann::json::array();
        for (int d = 0; d < env_.dim; ++d) {
          lo.push_back(w.lo[d]);
          hi.push_back(w.hi[d]);
        }
        const double o = box < drained_out_.size() ? drained_out_[box] : 0.0;
        const double q = box < drain_discharge_.size() ? drain_discharge_[box] : 0.0;
        total_out += o;
        total_rate += q;
        walls.push_back(
            {{"box lower [m]", lo},
             {"box upper [m]", hi},
             {"head H [m]", w.series.empty() ? nlohmann::json(w.value) : nlohmann::json(w.series)},
             {std::string("water out") + volume, o},
             {std::string("discharge") + rate, q}});
      }
      out["drained_walls (water out < 0: in)"] = walls;
      out[std::string("water out through the drained walls") + volume] = total_out;
      out[std::string("discharge through the drained walls") + rate] = total_rate;
    }
    if (drained_surface_) {
      out[std::string("water out through the drained surface") + volume] = surface_out_;
      out[std::string("discharge through the drained surface") + rate] = surface_discharge_;
      if (!free_water_on_.empty())
        out["drained surface particles under free water, at its pressure (last step)"] =
            free_water_surface_;
    }
    out["flow sub-steps per step, mean"] =
        flow_steps_ > 0 ? double(flow_substeps_) / double(flow_steps_) : 0.0;
    out["flow sub-steps per step, most"] = flow_substeps_max_;
  }
  if (surface_pressure_ > 0) out["surface_pressure q [Pa]"] = surface_pressure_;
  if (initial_yield_excess_ > -1e300)
    out["initial stress: largest yield function f / (|tr sigma| + sqrt(J2) + c)"] =
        initial_yield_excess_;
  return out;
}

}  // namespace geohazard::sph
