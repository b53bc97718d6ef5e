// The SPH soil module's initial state: the K0 stress of a box source, the stress, pore pressure
// and per-particle values read from a particle file, the trigger's pore pressure, the residual
// zone, and the check of the initial stress against the strength.
#include "sph/soil.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/hdf5_file.h"
#include "core/log.h"

namespace geohazard::sph {
void SoilModule::set_k0_stress(ParticleSet& ps) const {
  const int dim = ps.dim(), up = dim - 1;
  const double dp = env_.dp, g = -env_.gravity[up];
  const double* x = ps.data(Field::position);
  const double* m = ps.data(Field::mass);
  const std::int32_t* kind = ps.kind();
  const std::int32_t* material = ps.material();
  double* s = ps.data(Field::stress);
  // Columns of width dp from the leftmost particle, so that lattice particles bin exactly.
  double lo[2] = {1e300, 1e300};
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (kind[i] == Kind::fluid)
      for (int d = 0; d < up; ++d) lo[d] = std::min(lo[d], x[dim * i + d]);
  struct Entry {
    long column[2];
    double z;
    std::size_t i;
  };
  std::vector<Entry> order;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (kind[i] != Kind::fluid) continue;
    Entry e{{0, 0}, x[dim * i + up], i};
    for (int d = 0; d < up; ++d) e.column[d] = std::lround((x[dim * i + d] - lo[d]) / dp);
    order.push_back(e);
  }
  // Each column from the top down; ties in height by index, so the order is fixed.
  std::sort(order.begin(), order.end(), [](const Entry& a, const Entry& b) {
    if (a.column[0] != b.column[0]) return a.column[0] < b.column[0];
    if (a.column[1] != b.column[1]) return a.column[1] < b.column[1];
    if (a.z != b.z) return a.z > b.z;
    return a.i < b.i;
  });
  const double area = std::pow(dp, dim - 1);  // of a column [m^(dim-1)] (2D: per metre)
  double above = 0;                           // mass above in the column [kg]
  for (std::size_t k = 0; k < order.size(); ++k) {
    if (k == 0 || order[k].column[0] != order[k - 1].column[0] ||
        order[k].column[1] != order[k - 1].column[1])
      above = 0;
    const std::size_t i = order[k].i;
    const double sv = -g * (above + 0.5 * m[i]) / area;  // tension positive
    above += m[i];
    const double k0 = materials_[material[i]].k0;
    for (int c = 0; c < 3; ++c) s[6 * i + c] = k0 * sv;
    s[6 * i + up] = sv;
  }
}

void SoilModule::set_water_table(ParticleSet& ps) {
  const int dim = ps.dim(), up = dim - 1;
  const double gamma_w = rho_w_ * std::abs(env_.gravity[up]);
  const double* x = ps.data(Field::position);
  const std::int32_t* kind = ps.kind();
  const std::int32_t* material = ps.material();
  double* s = ps.data(Field::stress);
  double* u = ps.data(Field::pore_pressure);
  pore_largest_ = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    u[i] = 0;
    if (kind[i] != Kind::fluid) continue;
    // Above the table an unsaturated material holds the hydrostatic suction, the others air.
    const SoilMaterial& mat = materials_[material[i]];
    u[i] = gamma_w * (water_table_ - x[dim * i + up]);
    if (!mat.unsaturated) u[i] = std::max(0.0, u[i]);
    pore_largest_ = std::max(pore_largest_, std::abs(u[i]));
    const double sv = s[6 * i + up] + bishop_chi(mat, u[i]) * u[i];  // effective
    const double k0 = materials_[material[i]].k0;
    for (int c = 0; c < 3; ++c) s[6 * i + c] = k0 * sv;
    s[6 * i + up] = sv;
  }
}

void SoilModule::warn_inadmissible_initial_stress(const ParticleSet& ps) {
  if (initial_stress_ == InitialStress::zero) return;
  // A K0 below the active ratio (or a file state beyond the cone) is not an equilibrium the soil
  // can hold: every such particle is returned to the cone in the first step, a sudden loss of
  // stress that the scene did not ask for.
  const double* s = ps.data(Field::stress);
  std::vector<std::size_t> outside(materials_.size(), 0), count(materials_.size(), 0);
  std::vector<double> largest(materials_.size(), 0.0);
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind()[i] != Kind::fluid) continue;
    const int k = ps.material()[i];
    ++count[k];
    const SoilLaw& law = materials_[k].law;
    if (law.model() == SoilLaw::Model::elastic) continue;
    const double* si = s + 6 * i;
    materials::Tensor2 t;
    t << si[0], si[3], si[5], si[3], si[1], si[4], si[5], si[4], si[2];
    const double f = law.yield_function(t, 0.0) / law.yield_scale(t);
    if (f > 1e-9) ++outside[k];
    largest[k] = std::max(largest[k], f);
    initial_yield_excess_ = std::max(initial_yield_excess_, f);
  }
  for (std::size_t k = 0; k < materials_.size(); ++k) {
    if (outside[k] == 0) continue;
    std::ostringstream m;
    m << (initial_stress_ == InitialStress::k0
              ? materials_[k].section + ".k0 = " + std::to_string(materials_[k].k0)
              : std::string("sph.soil.initial_stress_file"))
      << ": the initial stress of " << outside[k] << " of " << count[k] << " particles of "
      << "material '" << materials_[k].name << "' lies outside the yield surface ("
      << SoilLaw::name(materials_[k].law.model());
    if (strength_factor_ != 1) m << ", strength divided by sph.soil.strength_factor = " << strength_factor_;
    m << "), by at most " << largest[k]
      << " of the stress scale |tr sigma| + sqrt(J2) + c; they yield in the first step";
    if (strength_factor_ != 1)
      m << " (the trigger of the scene)";
    else if (initial_stress_ == InitialStress::k0)
      m << " (for c = 0 a K0 below the active ratio (1 - sin phi) / (1 + sin phi) does this)";
    else
      m << " (a mapped FEM state on its own yield surface overshoots it by the interpolation: "
           "about 1e-3 on a fine mesh, a few 1e-2 on a coarse one; more is a state the law "
           "cannot hold)";
    // Expected, so not a warning: the trigger, or a mapped state within 5 % of the surface.
    const bool expected = strength_factor_ != 1 ||
                          (initial_stress_ == InitialStress::file && largest[k] <= 5e-2);
    if (expected)
      core::Log::info(m.str());
    else
      core::Log::warning(m.str());
  }
}

void SoilModule::read_initial_stress(ParticleSet& ps) const {
  if (!core::Hdf5Reader(initial_stress_file_).has("stress"))
    throw core::InputError(initial_stress_file_, "stress",
                           "dataset 'stress' (6 values per soil particle) not found");
  const std::vector<double> s = read_particle_values(ps, "stress", 6);
  std::copy(s.begin(), s.end(), ps.data(Field::stress));
}

std::vector<double> SoilModule::read_particle_values(const ParticleSet& ps,
                                                     const std::string& dataset,
                                                     int per_particle) const {
  const std::vector<double> data = core::Hdf5Reader(initial_stress_file_).read_real(dataset);
  // The file lists the soil particles in id order.
  std::vector<std::pair<std::int32_t, std::size_t>> soil;
  for (std::size_t i = 0; i < ps.size(); ++i)
    if (ps.kind()[i] == Kind::fluid) soil.emplace_back(ps.id()[i], i);
  std::sort(soil.begin(), soil.end());
  const std::size_t per = static_cast<std::size_t>(per_particle);
  if (data.size() != per * soil.size()) {
    std::ostringstream m;
    m << "dataset '" << dataset << "' holds " << data.size() << " values; the scene has "
      << soil.size() << " soil particles, so " << per * soil.size() << " are needed";
    throw core::InputError(initial_stress_file_, dataset, m.str());
  }
  std::vector<double> out(per * ps.size(), 0.0);
  for (std::size_t k = 0; k < soil.size(); ++k)
    for (std::size_t c = 0; c < per; ++c) {
      const double v = data[per * k + c];
      if (!std::isfinite(v))
        throw core::InputError(initial_stress_file_, dataset, "holds a non-finite value");
      out[per * soil[k].second + c] = v;
    }
  return out;
}

void SoilModule::read_pore_pressure(ParticleSet& ps) const {
  const std::vector<double> u = read_particle_values(ps, "pore_pressure");
  std::copy(u.begin(), u.end(), ps.data(Field::pore_pressure));
}

void SoilModule::start_with_trigger_pore_pressure(ParticleSet& ps) const {
  // The total stress sigma' - u I stays: the rise of u comes off the effective stress.
  const std::vector<double> trigger = read_particle_values(ps, "pore_pressure_trigger");
  double* u = ps.data(Field::pore_pressure);
  double largest_rise = 0, largest_fall = 0;
  long raised = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind()[i] != Kind::fluid) continue;
    const double rise = trigger[i] - u[i];
    largest_rise = std::max(largest_rise, rise);
    largest_fall = std::max(largest_fall, -rise);
    raised += rise > 0 ? 1 : 0;
    u[i] = trigger[i];
  }
  std::ostringstream m;
  m << "sph.soil: the runout starts with the trigger's pore pressure (pore_pressure_trigger of "
    << initial_stress_file_ << ", sph.soil.pore_pressure_trigger): raised at " << raised
    << " particles, by up to " << largest_rise << " Pa (lowered by up to " << largest_fall
    << " Pa), the total stress kept";
  core::Log::info(m.str());
}

void SoilModule::soften_residual_zone(ParticleSet& ps) {
  if (residual_zone_ == ResidualZone::none) return;
  const char* name = residual_zone_ == ResidualZone::all       ? "all"
                     : residual_zone_ == ResidualZone::plastic ? "plastic"
                                                               : "saturated";
  std::vector<double> value;
  if (residual_zone_ != ResidualZone::all) {
    // The saturated zone is the one the runout starts with: the trigger's, when it has one.
    const char* dataset = residual_zone_ == ResidualZone::plastic ? "plastic_strain"
                          : trigger_                              ? "pore_pressure_trigger"
                                                                  : "pore_pressure";
    if (initial_stress_file_.empty() || !core::Hdf5Reader(initial_stress_file_).has(dataset))
      throw core::InputError(source_file_, "sph.soil.residual_zone",
                             std::string(name) + " needs the dataset '" + dataset +
                                 "' of the particle file" +
                                 (initial_stress_file_.empty() ? "" : " " + initial_stress_file_) +
                                 (residual_zone_ == ResidualZone::plastic
                                      ? " (the coupling maps it from an elasto-plastic fem stage)"
                                      : " (the coupling maps it from a fem stage with pore "
                                        "pressure)"));
    value = read_particle_values(ps, dataset);
  }
  double* eps_p = ps.data(Field::plastic_strain);
  std::vector<long> softened(materials_.size(), 0);
  long in_zone = 0;
  for (std::size_t i = 0; i < ps.size(); ++i) {
    if (ps.kind()[i] != Kind::fluid) continue;
    if (!value.empty() && !(value[i] > 0)) continue;
    ++in_zone;
    const materials::Strength& st = materials_[ps.material()[i]].law.strength();
    if (st.softening == materials::SofteningLaw::none) continue;
    eps_p[i] = st.softening == materials::SofteningLaw::linear ? st.eps_r : 30 * st.eps_r;
    ++softened[ps.material()[i]];
  }
  std::ostringstream m;
  m << "sph.soil: residual_zone = " << name << ": ";
  long total = 0;
  for (std::size_t k = 0; k < materials_.size(); ++k) {
    if (softened[k] == 0) continue;
    m << (total > 0 ? ", " : "") << softened[k] << " particles of '" << materials_[k].name << "'";
    total += softened[k];
  }
  residual_particles_ = total;
  if (total == 0) {
    m << "no particle starts at its residual strength (" << in_zone
      << " in the zone, none of a material with softening)";
    core::Log::warning(m.str());
    return;
  }
  m << " start at their residual strength";
  if (in_zone > total)
    m << " (" << in_zone - total << " more in the zone keep theirs: their materials have no "
      << "softening)";
  core::Log::info(m.str());
}

}  // namespace geohazard::sph
