#include "coupling/coupling_stage.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "core/clock.h"
#include "core/error.h"
#include "core/files.h"
#include "core/hdf5_file.h"
#include "core/log.h"
#include "core/parameters.h"
#include "core/vtk_writer.h"
#include "fem_init/settings.h"

namespace geohazard::coupling {

void CouplingStage::declare_parameters(core::ParameterSchema& s) {
  s.add_text("coupling", "moving", "",
             "FEM materials (physical surface names, comma list) whose cells are seeded with SPH "
             "particles on the lattice of sph.dp from the lower corner of geometry.tank; each "
             "becomes the SPH soil material of the same name in sph.soil.materials (or the one "
             "material when that list is empty)");
  s.add_text("coupling", "rigid", "",
             "FEM materials (comma list) that stay in place as the ground: their boundary with "
             "the moving materials and their upward-facing outer boundary become SPH wall lines "
             "(added to geometry.wall_lines; written to coupling/ground.csv)");
  s.add_real("coupling", "at_rest_time", 0, 0, 1e6, "s",
             "settling time of the at-rest check: the mapped state run in SPH under gravity with "
             "strength_factor 1 (files in coupling/at_rest/), its stress drift and speed "
             "reported in run.json; 0: no check");
  s.add_real("coupling", "at_rest_damping", 0, 0, 1e6, "1/s",
             "viscous damping C_d during the at-rest check; 0 keeps sph.soil.viscous_damping");
  s.add_real("coupling", "at_rest_limit", 0.02, 0, 10, "-",
             "largest drift of the effective stress relative to the local total |sigma_v| "
             "(the weight, pore water and free water it carries; below three spacings) that "
             "passes the at-rest check");
  s.add_real("coupling", "trigger_fos_multiple", 0, 0, 100, "-",
             "failure trigger from the FEM factor of safety: > 0 divides the strength of the "
             "runout by this multiple of the FoS (sph.soil.strength_factor = multiple x FoS; "
             "needs fem.factor_of_safety.enabled and leaves sph.soil.strength_factor at 1); "
             "e.g. 1.2: the slope 20 % weaker than its limit state; 0: off");
  s.add_bool("coupling", "require_at_rest", false,
             "stop with exit status 3 before the runout when the at-rest check fails");
}

CouplingStage::CouplingStage(const core::Parameters& prm) : scene_file_(prm.source_file()) {
  moving_ = prm.list("coupling.moving");
  if (moving_.empty())
    throw core::InputError(scene_file_, "coupling.moving",
                           "the coupling stage needs the moving materials (FEM material names)");
  const fem_init::FemSettings fem = fem_init::read_settings(prm);
  for (const auto& m : fem.materials) density_[m.name] = m.rho;
  sph_materials_ = prm.list("sph.soil.materials");
  if (sph_materials_.empty() && moving_.size() > 1)
    throw core::InputError(scene_file_, "sph.soil.materials",
                           "several moving materials need one SPH soil material each: list them "
                           "here (sph.soil.materials = " + prm.text("coupling.moving") + ")");
  // A consolidating runout after a steady seepage carries the FEM materials' hydraulics too.
  const bool flow = prm.text("sph.soil.pore_pressure") == "consolidating" &&
                    fem.pore_pressure == fem_init::PorePressureModel::seepage;
  for (const auto& m : fem.materials) {
    if (std::find(moving_.begin(), moving_.end(), m.name) == moving_.end()) continue;
    auto& law = laws_[m.name];
    auto number = [](double v) {  // the shortest of 15 or 17 digits that reads back as v
      std::ostringstream o;
      o.precision(15);
      o << v;
      if (std::strtod(o.str().c_str(), nullptr) == v) return o.str();
      o.str("");
      o.precision(17);
      o << v;
      return o.str();
    };
    law["density"] = number(m.rho);
    law["youngs_modulus"] = number(m.E);
    law["poisson_ratio"] = number(m.nu);
    if (flow) {
      // The runout's pore water flows with the soil the FEM seepage solved: its conductivities
      // k_h and k_v and its retention law.
      law["hydraulic_conductivity"] = number(m.k_h);
      if (m.k_v != m.k_h) law["vertical_hydraulic_conductivity"] = number(m.k_v);
      const materials::Retention& r = m.retention;
      law["retention"] = r.law == materials::RetentionLaw::gardner ? "gardner" : "van_genuchten";
      law["g_a"] = number(r.g_a);
      law["g_n"] = number(r.g_n);
      law["g_l"] = number(r.g_l);
      law["k_rel_min"] = number(r.k_rel_min);
    }
    if (!m.plastic()) continue;
    const bool dp = m.model == fem_init::ConstitutiveModel::drucker_prager;
    law["model"] = dp ? "drucker_prager" : "mohr_coulomb";
    law["cohesion"] = number(m.strength.c0);
    law["friction_angle"] = number(m.strength.phi0 * 180.0 / M_PI);
    law["dilation_angle"] = number(m.strength.psi * 180.0 / M_PI);
    if (dp) {
      law["dp_match"] = prm.text("fem.plasticity.dp_match");
      law["tension_cutoff"] = number(m.strength.tension_cutoff);
    }
  }
  rigid_ = prm.list("coupling.rigid");
  for (const auto& name : rigid_) {
    if (!density_.count(name))
      throw core::InputError(scene_file_, "coupling.rigid",
                             "'" + name + "' is not a material of fem.materials");
    if (std::find(moving_.begin(), moving_.end(), name) != moving_.end())
      throw core::InputError(scene_file_, "coupling.rigid",
                             "'" + name + "' is listed as moving and as rigid");
  }
  for (const auto& name : moving_) {
    if (!density_.count(name))
      throw core::InputError(scene_file_, "coupling.moving",
                             "'" + name + "' is not a material of fem.materials");
    if (!sph_materials_.empty() &&
        std::find(sph_materials_.begin(), sph_materials_.end(), name) == sph_materials_.end())
      throw core::InputError(scene_file_, "coupling.moving",
                             "moving material '" + name + "' is not in sph.soil.materials");
  }
  fos_multiple_ = prm.real("coupling.trigger_fos_multiple");
  if (fos_multiple_ > 0 && !fem.factor_of_safety.enabled)
    throw core::InputError(scene_file_, "coupling.trigger_fos_multiple",
                           "the trigger from the factor of safety needs the strength reduction "
                           "of the fem stage: set fem.factor_of_safety.enabled = true");
  if (fos_multiple_ > 0 && prm.real("sph.soil.strength_factor") != 1)
    throw core::InputError(scene_file_, "sph.soil.strength_factor",
                           "coupling.trigger_fos_multiple sets the strength factor from the "
                           "factor of safety: leave this key at 1");
  if (prm.integer("sph.dimension") != 2)
    throw core::InputError(scene_file_, "sph.dimension", "the coupling stage maps 2D states");
  dp_ = prm.real("sph.dp");
  const auto tank = prm.tuples("geometry.tank");
  if (tank.size() != 1 || tank.front().size() != 4)
    throw core::InputError(scene_file_, "geometry.tank", "one 2D box x0,y0,x1,y1 expected");
  origin_ = {tank.front()[0], tank.front()[1]};
}


std::vector<std::string> CouplingStage::carry_laws(core::Parameters& prm,
                                                   const core::ParameterSchema& schema) const {
  std::vector<std::string> log;
  for (const auto& name : moving_) {
    const std::string sec = sph_materials_.empty() ? "sph.soil" : "sph.soil." + name;
    std::ostringstream line;
    line << "coupling: the SPH law of '" << name << "' (" << sec << ") is fem.materials':";
    for (const auto& [key, value] : laws_.at(name)) {
      const std::string path = sec + "." + key;
      const std::string& given = prm.text(path);
      std::string fallback;
      for (const auto& e : schema.entries())
        if (e.section == "sph.soil" && e.key == key) fallback = e.default_value;
      if (!core::same_setting(given, value) && !core::same_setting(given, fallback))
        throw core::InputError(scene_file_, path,
                               "is " + given + ", but fem.materials gives '" + name + "' " + key +
                                   " = " + value +
                                   ": with the coupling stage a moving material keeps its FEM "
                                   "law; remove the key (the failure triggers are "
                                   "sph.soil.strength_factor and residual_zone)");
      prm.set(path, value);
      line << ' ' << key << " = " << value;
    }
    if (!laws_.at(name).count("model"))
      line << "; its FEM law is elastic, so the strength is " << sec << "'s ("
           << prm.text(sec + ".model") << ")";
    log.push_back(line.str());
  }
  return log;
}

std::string CouplingStage::wall_lines() const {
  std::ostringstream out;
  out.precision(17);
  for (std::size_t l = 0; l < ground_.size(); ++l) {
    if (l > 0) out << "; ";
    for (std::size_t k = 0; k < ground_[l].size(); ++k) out << (k > 0 ? "," : "") << ground_[l][k];
  }
  return out.str();
}

std::string CouplingStage::particle_file(const std::string& output_dir) {
  return output_dir + "/coupling/particles_t0.h5";
}

nlohmann::ordered_json CouplingStage::run(const std::string& output_dir) {
  const std::string state_file = output_dir + "/fem/fem_state.h5";
  auto t0 = std::chrono::steady_clock::now();
  const fem_init::FemState state = fem_init::read_fem_state(state_file);
  const double read_seconds = core::seconds_since(t0);
  t0 = std::chrono::steady_clock::now();
  SeedOptions options;
  options.dp = dp_;
  options.origin = origin_;
  for (std::size_t k = 0; k < moving_.size(); ++k) {
    int id = -1;
    for (const auto& [i, name] : state.material_names)
      if (name == moving_[k]) id = i;
    if (id < 0)
      throw core::InputError(state_file, "material names",
                             "moving material '" + moving_[k] + "' has no cells in the FEM state");
    const auto it = std::find(sph_materials_.begin(), sph_materials_.end(), moving_[k]);
    options.moving[id] = it == sph_materials_.end() ? 0 : static_cast<std::int32_t>(it - sph_materials_.begin());
    options.density[id] = density_.at(moving_[k]);
  }
  particles_ = seed_particles(state, options);
  const double seed_seconds = core::seconds_since(t0);
  nlohmann::ordered_json trigger;
  if (fos_multiple_ > 0) {
    if (!state.has_factor_of_safety())
      throw core::InputError(state_file, "strength_reduction/bracket",
                             "coupling.trigger_fos_multiple needs the factor of safety, which "
                             "this state file does not hold");
    const bool bracketed = state.fos_stable > 0 && state.fos_failed > 0;
    const double fos = bracketed ? state.factor_of_safety()
                                 : (state.fos_stable > 0 ? state.fos_stable : state.fos_failed);
    strength_factor_ = fos_multiple_ * fos;
    std::ostringstream m;
    m << "coupling: the runout starts with the strength divided by " << strength_factor_ << " = "
      << fos_multiple_ << " x the factor of safety " << fos;
    if (!bracketed)
      m << (state.fos_stable > 0 ? " (a lower bound: stable up to fem.factor_of_safety.max_factor)"
                                 : " (an upper bound: the slope fails at the smallest factor)");
    if (bracketed)
      core::Log::info(m.str());
    else
      core::Log::warning(m.str());
    trigger = {{"factor of safety", fos},
               {"bracketed", bracketed},
               {"multiple", fos_multiple_},
               {"sph.soil.strength_factor", strength_factor_}};
  }
  std::vector<int> rigid_ids;
  for (const auto& name : rigid_) {
    for (const auto& [i, n] : state.material_names)
      if (n == name) rigid_ids.push_back(i);
  }
  ground_ = ground_lines(state, rigid_ids);

  nlohmann::ordered_json record;
  record["state"] = "fem/fem_state.h5";
  record["particle file"] = "coupling/particles_t0.h5";
  record["dp [m]"] = dp_;
  record["particles"] = particles_.size();
  for (const auto& [id, fem_mass] : particles_.fem_mass) {
    const std::string& name = state.material_names.at(id);
    std::size_t n = 0;
    double mass = 0;
    for (std::size_t p = 0; p < particles_.size(); ++p)
      if (particles_.fem_material[p] == id) {
        ++n;
        mass += particles_.mass[p];
      }
    if (n == 0) {
      std::ostringstream m;
      m << "moving material '" << name << "' holds no lattice point at dp = " << dp_
        << " m (thinner than the particle spacing)";
      throw core::InputError(scene_file_, "sph.dp", m.str());
    }
    record["materials"][name] = {{"particles", n},
                                 {"FEM mass [kg/m]", fem_mass},
                                 {"particle mass [kg/m]", mass},
                                 {"mass per particle / (rho dp^2)", mass / double(n) /
                                                                        (density_.at(name) * dp_ * dp_)}};
  }

  namespace fs = std::filesystem;
  t0 = std::chrono::steady_clock::now();
  fs::create_directories(fs::path(output_dir) / "coupling");
  {
    core::Hdf5Writer out(particle_file(output_dir));
    out.write("position", particles_.position);
    out.write("material", particles_.material);
    out.write("stress", particles_.stress);
    out.write("mass", particles_.mass);
    if (!particles_.pore_pressure.empty()) out.write("pore_pressure", particles_.pore_pressure);
    if (!particles_.plastic_strain.empty()) out.write("plastic_strain", particles_.plastic_strain);
    if (!particles_.pore_pressure_trigger.empty())
      out.write("pore_pressure_trigger", particles_.pore_pressure_trigger);
    out.attribute("source", state_file);
    // What the SPH stage takes from the coupling besides the particles: a rerun from it
    // (`geohazard run --from sph`) reads them back with restore().
    if (!state_keys_.empty()) out.attribute("scene keys", state_keys_);
    out.attribute("strength factor", strength_factor_);
    out.attribute("ground lines", wall_lines());
    out.close();
  }
  {
    std::ostringstream csv;
    csv.precision(17);
    csv << "line,x [m],y [m]\n";
    for (std::size_t l = 0; l < ground_.size(); ++l)
      for (std::size_t k = 0; k + 1 < ground_[l].size(); k += 2)
        csv << l << ',' << ground_[l][k] << ',' << ground_[l][k + 1] << '\n';
    core::write_file_atomically(output_dir + "/coupling/ground.csv", csv.str());
  }
  record["ground lines"] = ground_.size();
  if (!trigger.empty()) record["trigger"] = trigger;
  std::vector<core::PointField> fields = {
      {"stress [Pa]", 6, particles_.stress.data(), nullptr},
      {"mass [kg]", 1, particles_.mass.data(), nullptr},
      {"material [-]", 1, nullptr, particles_.material.data()},
      {"FEM material id [-]", 1, nullptr, particles_.fem_material.data()}};
  if (!particles_.pore_pressure.empty())
    fields.push_back({"pore pressure [Pa]", 1, particles_.pore_pressure.data(), nullptr});
  if (!particles_.plastic_strain.empty())
    fields.push_back({"FEM plastic strain [-]", 1, particles_.plastic_strain.data(), nullptr});
  if (!particles_.pore_pressure_trigger.empty())
    fields.push_back(
        {"trigger pore pressure [Pa]", 1, particles_.pore_pressure_trigger.data(), nullptr});
  core::write_vtp(output_dir + "/coupling/particles_t0.vtp", 2, particles_.size(),
                  particles_.position.data(), fields);
  record["wall time reading the FEM state [s]"] = read_seconds;
  record["wall time seeding and mapping [s]"] = seed_seconds;
  record["wall time writing the particles [s]"] = core::seconds_since(t0);
  std::ostringstream m;
  m << "coupling: " << particles_.size() << " particles seeded at dp = " << dp_ << " m";
  core::Log::info(m.str());
  return record;
}

void CouplingStage::restore(const std::string& output_dir) {
  const std::string file = particle_file(output_dir);
  const core::Hdf5Reader in(file);
  for (const char* name : {"strength factor", "ground lines"})
    if (!in.has_attribute(name))
      throw core::InputError(file, name,
                             "the particle file holds no such attribute (written by an older "
                             "geohazard): run the coupling stage again (--from coupling)");
  strength_factor_ = in.real_attribute("strength factor");
  ground_.clear();
  for (const auto& line : core::split_trimmed(in.text_attribute("ground lines"), ';')) {
    std::vector<double> xy;
    for (const auto& v : core::split_trimmed(line, ',')) xy.push_back(std::stod(v));
    if (!xy.empty()) ground_.push_back(std::move(xy));
  }
  if (strength_factor_ > 0) {
    std::ostringstream m;
    m << "coupling: the runout starts with the strength divided by " << strength_factor_
      << ", as the coupling stage of " << file << " set it";
    core::Log::info(m.str());
  }
}

}  // namespace geohazard::coupling
