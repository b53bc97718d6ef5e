#include "fem_init/settings.h"

#include <cmath>
#include <filesystem>
#include <sstream>

#include "core/error.h"

namespace geohazard::fem_init {

void declare_parameters(core::ParameterSchema& s) {
  s.add_text("fem", "mesh", "",
             "site mesh, relative to the scene file: a gmsh .geo (meshed into quadrilaterals at "
             "load), a .msh, or a survey profile .csv (format: docs/design.md), meshed as "
             "`geohazard mesh` does at its mesh_size times fem.mesh_size_factor, the .geo and "
             ".msh written under fem/");
  s.add_integer("fem", "refinements", 0, 0, 10, "global refinements of the gmsh mesh");
  s.add_real("fem", "mesh_size_factor", 1.0, 1e-3, 1e3, "-",
             "gmsh Mesh.MeshSizeFactor applied to the sizes of a .geo; for a profile .csv it "
             "multiplies the CSV's mesh_size");
  s.add_integer("fem", "degree", 2, 1, 3,
                "polynomial degree of the displacement (2 represents the linear geostatic "
                "stress of a uniform layer exactly)");
  s.add_real("fem", "gravity", 9.81, 0, 100, "m/s^2", "gravitational acceleration, acting in -y");
  s.add_text("fem", "materials", "",
             "properties of each physical surface: 'name: rho = .., E = .., nu = .., K0 = .., "
             "k_h = .., k_v = .., g_a = .., g_n = .., g_l = .., k_rel_min = ..; name: ...' with "
             "rho [kg/m^3] bulk density, E [Pa], nu [-], K0 [-] (default nu/(1-nu)), k_h, k_v "
             "[m/s]; unsaturated: hydraulic = van_genuchten|gardner (van_genuchten), g_a [1/m] "
             "(default 1; Gardner's alpha for gardner), g_n [-] (2), g_l [-] (0.5), k_rel_min "
             "[-] (1e-4); plasticity: model = elastic|mohr_coulomb|drucker_prager (elastic), c "
             "[Pa] effective cohesion, phi [deg] friction angle, psi [deg] dilation angle (0), "
             "sigma_t [Pa] tension cut-off (none)");
  s.add_text("fem", "boundaries", "",
             "support of each physical curve: 'name: fixed|roller_x|roller_y|free; ...' "
             "(roller_x holds u_x, roller_y holds u_y); unnamed curves are free");
  s.add_text("fem", "water_loads", "",
             "free water standing on the ground (a reservoir, a pond, ponded leachate): 'name: "
             "level Z; ...' loads each named physical curve with the water pressure rho_w g (Z - "
             "y) where it lies below the level Z [m], normal to it (the total traction -p n; "
             "rho_w is fem.pore_pressure.water_density); give the pore pressure of the same level "
             "so that the effective traction under the water vanishes");
  s.add_selection("fem.geostatic", "method", "gravity", "gravity|k0",
                  "initial stress: elastic gravity loading, or the K0 procedure (level ground)");
  s.add_selection("fem.pore_pressure", "model", "none", "none|hydrostatic|seepage",
                  "pore pressure of the effective stress: dry, hydrostatic below the water "
                  "table, or steady saturated-unsaturated seepage (fem.seepage)");
  s.add_text("fem.seepage", "boundaries", "",
             "hydraulic condition of each physical curve: 'name: head H; name: flux q; name: "
             "seepage; ...' with total head H [m], inflow q [m/s] (rainfall > 0), seepage face "
             "(outflow at zero pressure where the water reaches it); unnamed curves: no flow");
  s.add_text("fem.seepage", "trigger_boundaries", "",
             "failure trigger: the hydraulic conditions of a second steady seepage (a raised "
             "leachate or reservoir level, rainfall), in the syntax of boundaries; each named "
             "curve replaces its condition in boundaries, the others keep theirs. Its pore "
             "pressure goes to the state file (quadrature/pore_pressure_trigger) and the SPH "
             "soil starts its runout with it (sph.soil.pore_pressure_trigger); empty: none");
  s.add_selection("fem.seepage", "method", "newton", "newton|picard|transient",
                  "iteration of the steady Richards equation: Newton with line search, or "
                  "under-relaxed Picard (both fall back to the transient march when they do "
                  "not converge), or the transient march from a hydrostatic start at once "
                  "(rain on dry soil)");
  s.add_selection("fem.seepage", "linear_solver", "auto", "auto|direct|amg",
                  "solver of the Newton systems (nonsymmetric): sparse LU (KLU), GMRES with "
                  "AMG, or auto: LU up to 200,000 head dofs (the unsaturated Jacobian, with "
                  "conductivities spread over decades, takes GMRES + AMG 100-300 iterations), "
                  "AMG above. Picard's symmetric systems always use CG with AMG");
  s.add_real("fem.seepage", "tolerance", 1e-8, 1e-14, 1e-2, "-",
             "stop of the iterations: max head change / head range");
  s.add_integer("fem.seepage", "max_iterations", 200, 1, 100000, "Newton or Picard iterations at most");
  s.add_real("fem.seepage", "relaxation", 0.7, 0.05, 1.0, "-",
             "under-relaxation of the head update of a Picard iteration");
  s.add_real("fem.pore_pressure", "water_table", 0, -1e6, 1e6, "m",
             "elevation z_w of the water table of the hydrostatic model");
  s.add_real("fem.pore_pressure", "water_density", 1000, 1, 1e5, "kg/m^3", "density of water");
  s.add_integer("fem.plasticity", "load_steps", 10, 1, 100000,
                "equal increments of gravity of elasto-plastic loading (each halved when its "
                "Newton iterations do not converge)");
  s.add_real("fem.plasticity", "tolerance", 1e-6, 1e-14, 1e-2, "-",
             "Newton stop: norm of the residual / norm of the external load");
  s.add_integer("fem.plasticity", "max_iterations", 60, 1, 1000,
                "Newton iterations of one increment before it is halved (at once when its "
                "residuals repeat exactly, a cycle that no more iterations leave)");
  s.add_integer("fem.plasticity", "max_step_cuts", 8, 0, 30,
                "halvings of the load increment; the loading has failed when an increment "
                "this small does not converge");
  s.add_selection("fem.plasticity", "dp_match", "plane_strain", "plane_strain|outer|inner",
                  "Mohr-Coulomb match of the Drucker-Prager materials");
  s.add_bool("fem.factor_of_safety", "enabled", false,
             "strength reduction: divide c' and tan(phi') of the plastic materials by F until "
             "gravity loading fails (Griffiths & Lane 1999); writes fem/factor_of_safety.csv");
  s.add_real("fem.factor_of_safety", "tolerance", 0.01, 1e-4, 1, "-",
             "width of the final bracket of F (stable, failed)");
  s.add_real("fem.factor_of_safety", "max_factor", 5, 1.01, 100, "-",
             "largest F tried; a slope still stable there reports FoS > max_factor");
  s.add_real("fem.factor_of_safety", "min_stiffness_ratio", 0.01, 0, 1, "-",
             "displacement jump: a loading that converges but whose last increment is softer "
             "than this share of its first (current stiffness parameter, Bergan et al. 1978) "
             "has failed, a mechanism; 0 counts non-convergence only");
  s.add_real("fem", "solver_tolerance", 1e-12, 1e-16, 1e-2, "-",
             "relative residual of the linear solves (CG with algebraic multigrid)");
}

namespace {

std::string trim(const std::string& s) {
  const auto a = s.find_first_not_of(" \t");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t");
  return s.substr(a, b - a + 1);
}

/// Splits "name: body; name: body" into (name, body) pairs.
std::vector<std::pair<std::string, std::string>> named_items(const std::string& file,
                                                             const std::string& key,
                                                             const std::string& text) {
  std::vector<std::pair<std::string, std::string>> out;
  for (const auto& item : core::split_trimmed(text, ';')) {
    if (item.empty()) continue;
    const auto colon = item.find(':');
    if (colon == std::string::npos)
      throw core::InputError(file, key, "item '" + item + "' has no 'name:'");
    const std::string name = trim(item.substr(0, colon));
    if (name.empty()) throw core::InputError(file, key, "item '" + item + "' has an empty name");
    for (const auto& [n, b] : out)
      if (n == name) throw core::InputError(file, key, "group '" + name + "' is given twice");
    out.emplace_back(name, trim(item.substr(colon + 1)));
  }
  return out;
}

double number(const std::string& file, const std::string& key, const std::string& what,
              const std::string& text) {
  std::size_t used = 0;
  double v = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || trim(text.substr(used)) != "" || !std::isfinite(v))
    throw core::InputError(file, key, what + ": '" + text + "' is not a number");
  return v;
}

MaterialProperties read_material(const std::string& file, const std::string& key,
                                 const std::string& name, const std::string& body) {
  MaterialProperties m;
  m.name = name;
  bool has_strength = false;
  for (const auto& assignment : core::split_trimmed(body, ',')) {
    const auto eq = assignment.find('=');
    if (eq == std::string::npos)
      throw core::InputError(file, key, "material '" + name + "': '" + assignment +
                                            "' is not 'property = value'");
    const std::string p = trim(assignment.substr(0, eq));
    const std::string what = "material '" + name + "', " + p;
    if (p == "hydraulic") {
      const std::string law = trim(assignment.substr(eq + 1));
      if (law == "van_genuchten")
        m.retention.law = materials::RetentionLaw::van_genuchten;
      else if (law == "gardner")
        m.retention.law = materials::RetentionLaw::gardner;
      else
        throw core::InputError(file, key, what + ": unknown hydraulic model '" + law +
                                              "' (van_genuchten, gardner)");
      continue;
    }
    if (p == "model") {
      const std::string law = trim(assignment.substr(eq + 1));
      if (law == "elastic")
        m.model = ConstitutiveModel::elastic;
      else if (law == "mohr_coulomb")
        m.model = ConstitutiveModel::mohr_coulomb;
      else if (law == "drucker_prager")
        m.model = ConstitutiveModel::drucker_prager;
      else
        throw core::InputError(file, key, what + ": unknown model '" + law +
                                              "' (elastic, mohr_coulomb, drucker_prager)");
      continue;
    }
    const double v = number(file, key, what, trim(assignment.substr(eq + 1)));
    auto positive = [&](double x) {
      if (!(x > 0)) throw core::InputError(file, key, what + " must be > 0, got " + trim(assignment.substr(eq + 1)));
      return x;
    };
    if (p == "rho")
      m.rho = positive(v);
    else if (p == "E")
      m.E = positive(v);
    else if (p == "nu") {
      if (!(v > -1 && v < 0.5))
        throw core::InputError(file, key, what + " must lie in (-1, 0.5)");
      m.nu = v;
    } else if (p == "K0")
      m.K0 = positive(v);
    else if (p == "k_h")
      m.k_h = positive(v);
    else if (p == "k_v")
      m.k_v = positive(v);
    else if (p == "g_a")
      m.retention.g_a = positive(v);
    else if (p == "g_n") {
      if (!(v > 1)) throw core::InputError(file, key, what + " must be > 1");
      m.retention.g_n = v;
    } else if (p == "g_l")
      m.retention.g_l = v;
    else if (p == "k_rel_min") {
      if (!(v > 0 && v <= 1)) throw core::InputError(file, key, what + " must lie in (0, 1]");
      m.retention.k_rel_min = v;
    } else if (p == "c") {
      if (!(v >= 0)) throw core::InputError(file, key, what + " must be >= 0 [Pa]");
      m.strength.c0 = m.strength.cr = v;
      has_strength = true;
    } else if (p == "phi" || p == "psi") {
      if (!(v >= 0 && v < 90))
        throw core::InputError(file, key, what + " must lie in [0, 90) degrees");
      (p == "phi" ? m.strength.phi0 : m.strength.psi) = v * M_PI / 180.0;
      if (p == "phi") m.strength.phir = m.strength.phi0;
      has_strength = true;
    } else if (p == "sigma_t") {
      if (!(v >= 0)) throw core::InputError(file, key, what + " must be >= 0 [Pa]");
      m.strength.tension_cutoff = v;
    } else
      throw core::InputError(file, key, "material '" + name + "': unknown property '" + p +
                                            "' (rho, E, nu, K0, k_h, k_v, hydraulic, g_a, g_n, g_l, k_rel_min, model, c, "
                                            "phi, psi, sigma_t)");
  }
  if (m.plastic() && !(m.strength.c0 > 0 || m.strength.phi0 > 0))
    throw core::InputError(file, key, "material '" + name +
                                          "': a plastic model needs c > 0 or phi > 0");
  if (!m.plastic() && has_strength)
    throw core::InputError(file, key, "material '" + name +
                                          "': c, phi or psi given for an elastic material; "
                                          "set model = mohr_coulomb or drucker_prager");
  if (m.strength.psi > m.strength.phi0)
    throw core::InputError(file, key, "material '" + name + "': psi must not exceed phi");
  return m;
}

/// 'name: head H; name: flux q; name: seepage; name: no_flow' of key.
std::map<std::string, HydraulicBoundary> hydraulic_boundaries(const std::string& file,
                                                              const std::string& key,
                                                              const std::string& text) {
  std::map<std::string, HydraulicBoundary> out;
  for (const auto& [name, body] : named_items(file, key, text)) {
    HydraulicBoundary b;
    std::vector<std::string> w;
    for (const auto& x : core::split_trimmed(body, ' '))
      if (!x.empty()) w.push_back(x);
    const std::string type = w.empty() ? "" : w[0];
    if ((type == "head" || type == "flux") && w.size() == 2) {
      b.type = type == "head" ? HydraulicBoundary::Type::head : HydraulicBoundary::Type::flux;
      b.value = number(file, key, "boundary '" + name + "', " + type, w[1]);
    } else if (type == "seepage" && w.size() == 1) {
      b.type = HydraulicBoundary::Type::seepage_face;
    } else if (type == "no_flow" && w.size() == 1) {
      b.type = HydraulicBoundary::Type::no_flow;
    } else {
      throw core::InputError(file, key, "boundary '" + name + "': '" + body +
                                            "' is not 'head H', 'flux q', 'seepage' or "
                                            "'no_flow'");
    }
    out[name] = b;
  }
  return out;
}

}  // namespace

FemSettings read_settings(const core::Parameters& prm) {
  FemSettings s;
  const std::string file = prm.source_file();
  s.scene_file = file;
  const std::string mesh = prm.text("fem.mesh");
  if (mesh.empty()) throw core::InputError(file, "fem.mesh", "the fem stage needs a mesh file");
  namespace fs = std::filesystem;
  fs::path mesh_path(mesh);
  if (mesh_path.is_relative()) mesh_path = fs::path(file).parent_path() / mesh_path;
  s.mesh_file = mesh_path.lexically_normal().string();
  s.refinements = static_cast<int>(prm.integer("fem.refinements"));
  s.size_factor = prm.real("fem.mesh_size_factor");
  s.degree = static_cast<int>(prm.integer("fem.degree"));
  s.gravity = prm.real("fem.gravity");
  s.solver_tolerance = prm.real("fem.solver_tolerance");

  for (const auto& [name, body] : named_items(file, "fem.materials", prm.text("fem.materials")))
    s.materials.push_back(read_material(file, "fem.materials", name, body));
  if (s.materials.empty())
    throw core::InputError(file, "fem.materials", "no material is given");

  for (const auto& [name, body] : named_items(file, "fem.boundaries", prm.text("fem.boundaries"))) {
    Support support;
    if (body == "fixed")
      support = Support::fixed;
    else if (body == "roller_x")
      support = Support::roller_x;
    else if (body == "roller_y")
      support = Support::roller_y;
    else if (body == "free")
      support = Support::free;
    else
      throw core::InputError(file, "fem.boundaries", "boundary '" + name + "': unknown support '" +
                                                         body + "' (fixed, roller_x, roller_y, free)");
    s.supports[name] = support;
  }

  for (const auto& [name, body] : named_items(file, "fem.water_loads", prm.text("fem.water_loads"))) {
    std::vector<std::string> w;
    for (const auto& x : core::split_trimmed(body, ' '))
      if (!x.empty()) w.push_back(x);
    if (w.size() != 2 || w[0] != "level")
      throw core::InputError(file, "fem.water_loads", "boundary '" + name + "': '" + body +
                                                          "' is not 'level Z'");
    s.water_loads[name] = number(file, "fem.water_loads", "boundary '" + name + "', level", w[1]);
  }

  s.method = prm.text("fem.geostatic.method") == "k0" ? GeostaticMethod::k0 : GeostaticMethod::gravity;
  if (s.method == GeostaticMethod::gravity && s.supports.empty())
    throw core::InputError(file, "fem.boundaries",
                           "gravity loading needs supports (at least one fixed boundary)");
  const std::string model = prm.text("fem.pore_pressure.model");
  s.pore_pressure = model == "hydrostatic" ? PorePressureModel::hydrostatic
                    : model == "seepage"   ? PorePressureModel::seepage
                                           : PorePressureModel::none;
  const std::string bkey = "fem.seepage.boundaries";
  s.seepage.boundaries = hydraulic_boundaries(file, bkey, prm.text(bkey));
  const std::string tkey = "fem.seepage.trigger_boundaries";
  s.seepage.trigger_boundaries = hydraulic_boundaries(file, tkey, prm.text(tkey));
  if (!s.seepage.trigger_boundaries.empty() && s.pore_pressure != PorePressureModel::seepage)
    throw core::InputError(file, tkey,
                           "a seepage trigger needs fem.pore_pressure.model = seepage (the "
                           "initial state's pore pressure from steady seepage)");
  if (s.pore_pressure == PorePressureModel::seepage) {
    bool has_head = false;
    for (const auto& [name, b] : s.seepage.boundaries)
      has_head = has_head || b.type == HydraulicBoundary::Type::head;
    if (!has_head)
      throw core::InputError(file, bkey, "steady seepage needs at least one 'head' boundary");
  }
  s.seepage.tolerance = prm.real("fem.seepage.tolerance");
  s.seepage.max_iterations = static_cast<int>(prm.integer("fem.seepage.max_iterations"));
  s.seepage.relaxation = prm.real("fem.seepage.relaxation");
  const std::string method = prm.text("fem.seepage.method");
  s.seepage.method = method == "picard"      ? SeepageMethod::picard
                     : method == "transient" ? SeepageMethod::transient
                                             : SeepageMethod::newton;
  const std::string solver = prm.text("fem.seepage.linear_solver");
  s.seepage.solver = solver == "direct" ? SeepageSolver::direct
                     : solver == "amg"  ? SeepageSolver::amg
                                        : SeepageSolver::automatic;
  s.plasticity.load_steps = static_cast<int>(prm.integer("fem.plasticity.load_steps"));
  s.plasticity.tolerance = prm.real("fem.plasticity.tolerance");
  s.plasticity.max_iterations = static_cast<int>(prm.integer("fem.plasticity.max_iterations"));
  s.plasticity.max_step_cuts = static_cast<int>(prm.integer("fem.plasticity.max_step_cuts"));
  const std::string match = prm.text("fem.plasticity.dp_match");
  s.plasticity.dp_match = match == "outer"   ? materials::DruckerPragerMatch::outer
                          : match == "inner" ? materials::DruckerPragerMatch::inner
                                             : materials::DruckerPragerMatch::plane_strain;
  s.factor_of_safety.enabled = prm.boolean("fem.factor_of_safety.enabled");
  s.factor_of_safety.tolerance = prm.real("fem.factor_of_safety.tolerance");
  s.factor_of_safety.max_factor = prm.real("fem.factor_of_safety.max_factor");
  s.factor_of_safety.min_stiffness_ratio = prm.real("fem.factor_of_safety.min_stiffness_ratio");
  if (s.factor_of_safety.enabled && !s.any_plastic())
    throw core::InputError(file, "fem.factor_of_safety.enabled",
                           "strength reduction needs at least one material with model = "
                           "mohr_coulomb or drucker_prager");
  if (s.factor_of_safety.enabled && s.method == GeostaticMethod::k0)
    throw core::InputError(file, "fem.factor_of_safety.enabled",
                           "strength reduction needs fem.geostatic.method = gravity");
  s.water_table = prm.real("fem.pore_pressure.water_table");
  s.water_density = prm.real("fem.pore_pressure.water_density");
  return s;
}

}  // namespace geohazard::fem_init
