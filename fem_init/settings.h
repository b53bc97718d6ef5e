#pragma once
/// Scene keys of the FEM initialisation stage and the settings read from them. Free of deal.II
/// headers, so that pipelines/ can declare the keys without compiling deal.II.
///
/// Groups of the mesh are addressed by their gmsh physical names:
///   set materials  = waste: rho = 1200, E = 5e6, nu = 0.3; foundation: rho = 2000, E = 5e7
///   set boundaries = base: fixed; left: roller_x; right: roller_x

#include <map>
#include <string>
#include <vector>

#include "core/parameters.h"
#include "materials/drucker_prager.h"
#include "materials/retention.h"

namespace geohazard::fem_init {

/// Stress-strain law of a material region.
enum class ConstitutiveModel {
  elastic,        ///< linear elastic (materials/elastic.h)
  mohr_coulomb,   ///< Mohr-Coulomb with corner returns (materials/mohr_coulomb.h)
  drucker_prager  ///< Drucker-Prager, match of fem.plasticity.dp_match (materials/drucker_prager.h)
};

/// Properties of one material region (a gmsh physical surface).
struct MaterialProperties {
  std::string name;     ///< physical surface name
  double rho = 2000.0;  ///< bulk density of the soil with its pore water [kg/m^3]
  double E = 1e7;       ///< Young's modulus, drained [Pa]
  double nu = 0.3;      ///< Poisson's ratio, drained [-]
  /// Earth pressure coefficient at rest K0 = sigma'_h / sigma'_v [-]; negative: nu / (1 - nu)
  /// (laterally confined elastic column).
  double K0 = -1.0;
  double k_h = 1e-5;  ///< horizontal hydraulic conductivity [m/s]
  double k_v = 1e-5;  ///< vertical hydraulic conductivity [m/s]
  /// Retention and relative conductivity of the seepage model: van Genuchten (PLAXIS g_a [1/m],
  /// g_n, g_l) or Gardner (g_a).
  materials::Retention retention;
  ConstitutiveModel model = ConstitutiveModel::elastic;
  /// Peak strength c'_0 [Pa], phi'_0 and psi [rad], tension cut-off [Pa] of a plastic model.
  materials::Strength strength;

  bool plastic() const { return model != ConstitutiveModel::elastic; }
  double k0_value() const { return K0 >= 0 ? K0 : nu / (1.0 - nu); }
};

/// Mechanical support of a boundary group.
enum class Support { free, fixed, roller_x, roller_y };

/// How the initial stresses are found.
enum class GeostaticMethod {
  k0,      ///< K0 procedure: sigma'_v from the overburden, sigma'_h = K0 sigma'_v (level ground)
  gravity  ///< elastic gravity loading: div sigma + rho g = 0 with the supports of the scene
};

/// Source of the pore pressures of the effective stress.
enum class PorePressureModel {
  none,         ///< dry: p = 0
  hydrostatic,  ///< p = rho_w g (z_w - z) below the water table z_w, 0 above
  seepage       ///< steady saturated-unsaturated seepage (fem_init/seepage.h)
};

/// Hydraulic condition of a boundary group.
struct HydraulicBoundary {
  enum class Type { head, flux, seepage_face, no_flow } type = Type::no_flow;
  double value = 0;  ///< total head [m] for head, inflow [m/s] (rainfall > 0) for flux
};

/// Iteration of the nonlinear steady Richards equation.
enum class SeepageMethod {
  newton,    ///< Newton's method with the exact Jacobian and a backtracking line search
  picard,    ///< Picard (fixed-point) iterations with under-relaxation
  transient  ///< the steady state as the end of transient flow (Seepage::march_to_steady)
};

/// Linear solver of the nonsymmetric Newton systems of the seepage iterations.
enum class SeepageSolver {
  automatic,  ///< direct up to SeepageSettings::direct_max_dofs head dofs, amg above
  direct,     ///< sparse LU (Trilinos Amesos, KLU)
  amg         ///< GMRES preconditioned with algebraic multigrid
};

struct SeepageSettings {
  std::map<std::string, HydraulicBoundary> boundaries;  ///< boundary name -> condition
  /// The second seepage of a failure trigger: conditions that replace those of boundaries.
  std::map<std::string, HydraulicBoundary> trigger_boundaries;
  SeepageMethod method = SeepageMethod::newton;
  SeepageSolver solver = SeepageSolver::automatic;
  /// Largest number of head dofs the automatic choice solves directly.
  static constexpr double direct_max_dofs = 2e5;
  double tolerance = 1e-8;         ///< stop: max |dh| / head range [-]
  int max_iterations = 200;        ///< Newton or Picard iterations
  double relaxation = 0.7;         ///< under-relaxation of the Picard head update [-]
};

/// Load stepping and Newton iterations of elasto-plastic gravity loading.
struct PlasticitySettings {
  int load_steps = 10;        ///< equal increments of gravity (halved on non-convergence)
  double tolerance = 1e-6;    ///< Newton stop: |residual| / |external load| [-]
  int max_iterations = 60;    ///< Newton iterations per increment before it is halved
  int max_step_cuts = 8;      ///< halvings: the loading fails when the smallest increment does
  materials::DruckerPragerMatch dp_match = materials::DruckerPragerMatch::plane_strain;
};

/// Strength reduction (Griffiths & Lane 1999): c' and tan(phi') divided by F until gravity
/// loading fails, by non-convergence or by a displacement jump; F is bracketed and bisected.
struct FactorOfSafetySettings {
  bool enabled = false;
  double tolerance = 0.01;  ///< width of the final bracket [F_stable, F_failed] [-]
  double max_factor = 5;    ///< largest F tried [-]
  /// A converged loading fails when the current stiffness parameter of its last increment
  /// falls below this (the displacement jump of a mechanism); 0: non-convergence only [-].
  double min_stiffness_ratio = 0.01;
};

struct FemSettings {
  std::string scene_file;  ///< the scene, for messages
  std::string mesh_file;   ///< resolved path of the .geo, .msh or survey profile .csv
  int refinements = 0;     ///< global refinements of the gmsh mesh
  double size_factor = 1;  ///< gmsh mesh size factor for .geo files [-]
  int degree = 2;          ///< polynomial degree of the displacement (FE_Q)
  double gravity = 9.81;   ///< [m/s^2], acting in -y
  double water_density = 1000.0;  ///< [kg/m^3]
  std::vector<MaterialProperties> materials;
  std::map<std::string, Support> supports;  ///< boundary name -> support
  /// fem.water_loads: boundary name -> level Z of the free water on it [m] (fem_init/water_load.h)
  std::map<std::string, double> water_loads;
  /// The same by boundary id of the mesh, set by the fem stage when it has read the mesh.
  std::map<unsigned, double> water_load_ids;
  GeostaticMethod method = GeostaticMethod::gravity;
  PorePressureModel pore_pressure = PorePressureModel::none;
  double water_table = 0;          ///< z_w of the hydrostatic model [m]
  double solver_tolerance = 1e-12; ///< relative residual of the CG solves [-]
  SeepageSettings seepage;
  PlasticitySettings plasticity;
  FactorOfSafetySettings factor_of_safety;
  /// The scene keys the state is made from, as JSON (fem_state.h5 attribute "scene keys", read
  /// by `geohazard run --from coupling`); empty: not written.
  std::string state_keys;

  bool any_plastic() const {
    for (const auto& m : materials)
      if (m.plastic()) return true;
    return false;
  }
};

/// Declares the keys of section `fem`.
void declare_parameters(core::ParameterSchema& schema);

/// Reads and checks the keys of section `fem` (group names are checked against the mesh later);
/// throws core::InputError naming the scene file and the key.
FemSettings read_settings(const core::Parameters& prm);

}  // namespace geohazard::fem_init
