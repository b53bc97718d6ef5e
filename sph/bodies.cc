// The bodies of an SPH scene: filling them from the geometry and pairing them through their
// interactions (docs/design.md, "Bodies and the water:soil interaction").
#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/machine.h"
#include "sph/sph_stage.h"

namespace geohazard::sph {

void SphStage::check_particle_memory() const {
  // The particles the sources will fill, counted from their sizes before any is filled: the
  // blocks and polygons on the lattice, the particle file, the wall lines' particles and the
  // layers behind the walled tank faces.
  const int dim = env_.dim;
  const double dp = env_.dp, cell = std::pow(dp, dim);
  double n = double(geometry_.file.size()) + double(geometry_.line_walls.size());
  for (const Box& b : geometry_.fluid) {
    double v = 1;
    for (int d = 0; d < dim; ++d) v *= std::max(0.0, b.upper[d] - b.lower[d]);
    n += v / cell;
  }
  for (const Polyline& p : geometry_.fluid_polygons) {
    double a = 0;
    for (std::size_t k = 0; k < p.points.size(); ++k) {
      const Point2& u = p.points[k];
      const Point2& w = p.points[(k + 1) % p.points.size()];
      a += u[0] * w[1] - w[0] * u[1];
    }
    n += 0.5 * std::abs(a) / cell;
  }
  for (int face = 0; face < 2 * dim; ++face) {
    if (!geometry_.walled[face]) continue;
    double area = geometry_.wall_layers * dp;
    for (int d = 0; d < dim; ++d)
      if (d != face / 2) area *= geometry_.tank.upper[d] - geometry_.tank.lower[d];
    n += area / cell;
  }
  // A floor on the bytes per particle: position, velocity and acceleration, mass, density and
  // its rate and one more scalar, which every module holds (docs/performance.md measures 323
  // for water with its neighbour lists). Only a scene that cannot fit even so is refused.
  const double floor_bytes = 8.0 * (3 * dim + 4);
  const double memory = core::physical_memory_bytes();
  if (n * floor_bytes > memory) {
    std::ostringstream m;
    m.precision(3);
    m << "the scene's sources would fill about " << n << " particles at dp = " << dp
      << " m, at least " << n * floor_bytes / 1e9 << " GB at " << floor_bytes
      << " bytes each, more than this machine's " << memory / 1e9
      << " GB of memory: a larger dp or smaller sources";
    throw core::InputError(prm_.source_file(), "sph.dp", m.str());
  }
}

void SphStage::fill_bodies(const std::vector<std::string>& names) {
  const std::string& file = prm_.source_file();
  const int dim = env_.dim;
  const double g = -env_.gravity[dim - 1];
  // One material table over the modules, so that each source names its material (and with it
  // its body) and a lattice point is filled once whatever body it goes to.
  std::vector<std::string> material_names;
  std::vector<double> densities;
  std::vector<std::size_t> offset, count;
  for (const auto& name : names) {
    if (std::count(names.begin(), names.end(), name) > 1)
      throw core::InputError(file, "sph.modules", "module '" + name + "' is listed twice (a "
                             "module makes one body; its materials are listed in its section)");
    offset.push_back(material_names.size());
    for (const auto& [m, rho] : module_materials(name, prm_)) {
      if (std::find(material_names.begin(), material_names.end(), m) != material_names.end())
        throw core::InputError(file, "sph." + name + ".materials",
                               "material name '" + m + "' is used by two modules");
      material_names.push_back(m);
      densities.push_back(rho);
    }
    count.push_back(material_names.size() - offset.back());
  }
  assign_source_materials(geometry_, material_names);
  // The particle file belongs to the first body: its material indices are that module's.
  for (std::size_t i = 0; i < geometry_.file.size(); ++i)
    if (static_cast<std::size_t>(geometry_.file.material[i]) >= count.front()) {
      std::ostringstream m;
      m << "particle " << i << " has material " << geometry_.file.material[i] << ", but the "
        << names.front() << " module (the first body, which the file fills) has " << count.front()
        << " material"
        << (count.front() == 1 ? " (index 0)"
                               : "s (indices 0 to " + std::to_string(count.front() - 1) + ")");
      throw core::InputError(geometry_.file.path, "material", m.str());
    }
  std::vector<int> body_of_material;
  for (std::size_t k = 0; k < names.size(); ++k)
    body_of_material.insert(body_of_material.end(), count[k], static_cast<int>(k));
  if (names.size() > 1) check_body_overlap(geometry_, env_.dp, body_of_material, names);

  ParticleSet all(dim);
  all.require(Field::pressure);
  env_.reference_depth = fill_particles(geometry_, env_.dp, densities, g, all);
  bodies_.resize(names.size());
  for (std::size_t k = 0; k < names.size(); ++k) {
    Body& b = bodies_[k];
    b.name = names[k];
    b.module = create_module(names[k], prm_, env_);
    if (names.size() == 1) {
      b.particles = std::move(all);
    } else {
      // The body's moving particles (material index made the module's own) and a copy of the
      // walls with the density of its first material; ids stay those of the common fill.
      b.particles = ParticleSet(dim);
      b.particles.require(Field::pressure);
      const double rho_wall = densities[offset[k]];
      const double volume = std::pow(env_.dp, dim);
      for (std::size_t i = 0; i < all.size(); ++i) {
        const bool wall = all.kind()[i] == Kind::wall;
        const int material = all.material()[i];
        if (!wall && body_of_material[material] != static_cast<int>(k)) continue;
        const std::size_t q = b.particles.add(
            all.data(Field::position) + dim * i, all.kind()[i],
            wall ? 0 : static_cast<std::int32_t>(material - offset[k]),
            wall ? rho_wall * volume : all.data(Field::mass)[i],
            wall ? rho_wall : all.data(Field::density)[i]);
        b.particles.id()[q] = all.id()[i];
        b.particles.data(Field::pressure)[q] = all.data(Field::pressure)[i];
        for (int d = 0; d < dim; ++d)
          b.particles.data(Field::velocity)[dim * q + d] = all.data(Field::velocity)[dim * i + d];
      }
    }
    for (Field f : b.module->fields()) b.particles.require(f);
    if (b.particles.has(Field::wall_mirror) || b.particles.has(Field::wall_image))
      fill_wall_fields(geometry_, b.particles);
    b.module->check_particles(b.particles);
    std::size_t n_fluid = 0;
    for (std::size_t i = 0; i < b.particles.size(); ++i)
      n_fluid += b.particles.kind()[i] == Kind::fluid;
    if (n_fluid == 0) {
      std::ostringstream m;
      if (names.size() == 1)
        m << "the fluid blocks hold no particle at dp = " << env_.dp << " m (empty fluid region)";
      else
        m << "no source fills the " << names[k] << " body at dp = " << env_.dp
          << " m (a source of one of its materials is missing or empty)";
      throw core::InputError(file, names.size() == 1 ? "geometry.fluid" : "geometry.fluid_materials",
                             m.str());
    }
  }
}

void SphStage::setup_interactions() {
  const std::string& file = prm_.source_file();
  // Interactions: the pairs of sph.interactions, or by default every pair of bodies whose
  // modules have one.
  const std::string interactions = prm_.text("sph.interactions");
  auto body_index = [&](const std::string& name) {
    for (std::size_t k = 0; k < bodies_.size(); ++k)
      if (bodies_[k].name == name) return k;
    std::string known;
    for (const auto& b : bodies_) known += (known.empty() ? "" : ", ") + b.name;
    throw core::InputError(file, "sph.interactions",
                           "unknown body '" + name + "' (the scene's bodies: " + known + ")");
  };
  auto add_pair = [&](std::size_t a, std::size_t b) {
    if (!has_interaction(bodies_[a].name, bodies_[b].name)) std::swap(a, b);
    if (!has_interaction(bodies_[a].name, bodies_[b].name))
      throw core::InputError(file, "sph.interactions",
                             "no interaction between '" + bodies_[a].name + "' and '" +
                                 bodies_[b].name + "' (known: " + interaction_names() + ")");
    for (const auto& q : pairs_)
      if (q.a == a && q.b == b)
        throw core::InputError(file, "sph.interactions",
                               "the pair " + bodies_[a].name + ":" + bodies_[b].name +
                                   " is listed twice");
    Pair q;
    q.a = a;
    q.b = b;
    q.interaction = create_interaction(bodies_[a].name, *bodies_[a].module, bodies_[b].name,
                                       *bodies_[b].module, prm_, env_);
    pairs_.push_back(std::move(q));
  };
  if (interactions == "all") {
    for (std::size_t a = 0; a < bodies_.size(); ++a)
      for (std::size_t b = a + 1; b < bodies_.size(); ++b)
        if (has_interaction(bodies_[a].name, bodies_[b].name) ||
            has_interaction(bodies_[b].name, bodies_[a].name))
          add_pair(a, b);
  } else if (interactions != "none") {
    std::stringstream list(interactions);
    std::string item;
    while (std::getline(list, item, ',')) {
      item.erase(0, item.find_first_not_of(" \t"));
      item.erase(item.find_last_not_of(" \t") + 1);
      if (item.empty()) continue;
      const auto colon = item.find(':');
      if (colon == std::string::npos)
        throw core::InputError(file, "sph.interactions",
                               "'" + item + "' is not a pair of bodies a:b (or all, none)");
      auto trim = [](std::string t) {
        t.erase(0, t.find_first_not_of(" \t"));
        t.erase(t.find_last_not_of(" \t") + 1);
        return t;
      };
      const std::size_t a = body_index(trim(item.substr(0, colon)));
      const std::size_t b = body_index(trim(item.substr(colon + 1)));
      if (a == b)
        throw core::InputError(file, "sph.interactions",
                               "'" + item + "' pairs a body with itself");
      add_pair(a, b);
    }
  }
  for (auto& q : pairs_) {
    for (Field f : q.interaction->fields_a()) bodies_[q.a].particles.require(f);
    for (Field f : q.interaction->fields_b()) bodies_[q.b].particles.require(f);
  }
}

}  // namespace geohazard::sph
