#include "pipelines/verify/verification.h"

#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "core/error.h"
#include "core/log.h"
#include "pipelines/plot_script.h"

namespace geohazard::pipelines {

int verify_dam_break(const VerifyOptions& options);
int verify_hydrostatic(const VerifyOptions& options);
int verify_hydrostatic_ground(const VerifyOptions& options);
int verify_k0_column(const VerifyOptions& options);
int verify_k0_layers(const VerifyOptions& options);
int verify_water_on_soil(const VerifyOptions& options);
int verify_slide_into_water(const VerifyOptions& options);
int verify_coupled_column(const VerifyOptions& options);
int verify_coupled_slope(const VerifyOptions& options);
int verify_fem_k0_column(const VerifyOptions& options);
int verify_bui_collapse(const VerifyOptions& options);
int verify_fem_slope(const VerifyOptions& options);
int verify_vertical_cut(const VerifyOptions& options);
int verify_soil_incline(const VerifyOptions& options);
int verify_base_shear(const VerifyOptions& options);
int verify_column_collapse(const VerifyOptions& options);
int verify_column_collapse_mu_i(const VerifyOptions& options);
int verify_fem_charny(const VerifyOptions& options);
int verify_fem_kozeny(const VerifyOptions& options);
int verify_fem_gardner(const VerifyOptions& options);
int verify_terzaghi(const VerifyOptions& options);
int verify_saturated_column(const VerifyOptions& options);
int verify_pond_column(const VerifyOptions& options);
int verify_free_water_column(const VerifyOptions& options);
int verify_submerged_slope(const VerifyOptions& options);
int verify_rainfall_column(const VerifyOptions& options);
int verify_charny_sph(const VerifyOptions& options);
int verify_ogata_banks(const VerifyOptions& options);
int verify_henry(const VerifyOptions& options);
int verify_convection_onset(const VerifyOptions& options);
int verify_unsaturated_column(const VerifyOptions& options);
int verify_head_rise(const VerifyOptions& options);
int verify_point_source(const VerifyOptions& options);

const std::vector<VerificationCase>& verification_cases() {
  static const std::vector<VerificationCase> cases = {
      {"dam-break", "Martin & Moyce (1952) and Koshizuka & Oka (1996) front position",
       verify_dam_break},
      {"hydrostatic", "water at rest in a tank: pressure against rho g depth", verify_hydrostatic},
      {"hydrostatic-ground",
       "water at rest over a 30 degree incline and in a circular bowl "
       "(wall lines): pressure against rho g depth",
       verify_hydrostatic_ground},
      {"k0-column", "elastic soil column under gravity: sigma_v = rho g d, sigma_h = K0 sigma_v",
       verify_k0_column},
      {"k0-layers",
       "two soil materials layered in a K0 column: stress in each layer against "
       "the overburden closed form",
       verify_k0_layers},
      {"water-on-soil",
       "water over a soil layer at rest (two bodies): soil sigma_v against the "
       "water's weight plus its own, water pressure against rho g depth",
       verify_water_on_soil},
      {"slide-into-water",
       "a granular slide on a 45 degree ramp into a water layer: the first "
       "impulse wave's largest amplitude against Heller & Hager (2010)",
       verify_slide_into_water},
      {"coupled-k0-column",
       "the FEM K0 column mapped onto SPH particles (fem, coupling, sph): "
       "mapped stress, particle mass and the drift of the mapped state at rest",
       verify_coupled_column},
      {"coupled-slope",
       "Griffiths & Lane's slope mapped from the FEM stage: stands with its "
       "strength, fails and runs out with the strength divided by 1.3 x FoS",
       verify_coupled_slope},
      {"fem-k0-column",
       "FEM: laterally confined elastic column under gravity, stresses against "
       "the linear closed form (gravity loading and K0 procedure)",
       verify_fem_k0_column},
      {"fem-slope",
       "FEM: factor of safety of Griffiths & Lane's (1999) 2:1 slope by strength "
       "reduction (1.4)",
       verify_fem_slope},
      {"fem-charny",
       "FEM: unconfined seepage through rectangular dams, discharge against "
       "Charny's exact value, seepage face",
       verify_fem_charny},
      {"fem-kozeny",
       "FEM: dam with a horizontal toe drain, discharge and phreatic line against "
       "Kozeny's solution",
       verify_fem_kozeny},
      {"fem-gardner",
       "FEM: steady infiltration through an unsaturated Gardner column against "
       "its closed form",
       verify_fem_gardner},
      {"bui-collapse",
       "Bui et al. (2008) collapse of a non-cohesive column: toe, wall height, "
       "failure line against time, largest surface slope against phi",
       verify_bui_collapse},
      {"vertical-cut",
       "undrained clay (phi = 0): a vertical cut stands at 0.8 H_c and fails at "
       "1.2 H_c, H_c = 3.83 c_u / gamma",
       verify_vertical_cut},
      {"soil-incline",
       "soil block on a 30 degree incline (a wall line): slides with g (sin 30 - "
       "cos 30 tan 20) on a 20 degree base, holds on a 35 degree one",
       verify_soil_incline},
      {"base-shear",
       "a soil layer stopped by a horizontal base: the mobilised basal friction "
       "against tan(delta) (friction base) and the soil's own strength sin(phi) (no-slip base)",
       verify_base_shear},
      {"column-collapse",
       "granular columns of aspect ratio 0.5 to 4 collapsing onto a rough "
       "base: deposit run-out (two ways) and final wall height against Lube et al. (2005)",
       verify_column_collapse},
      {"column-collapse-mu-i",
       "the granular columns of column-collapse with the mu(I) rheology of the soil cone "
       "(sph.soil.rheology = mu_i): the same deposit measures against Lube et al. (2005)",
       verify_column_collapse_mu_i},
      {"terzaghi",
       "two-phase soil: a saturated column loaded on its drained top consolidates; "
       "U(T_v) and the isochrones against Terzaghi's series",
       verify_terzaghi},
      {"saturated-column",
       "two-phase soil: a saturated column at rest with its water table at "
       "its drained top: sigma'_v = gamma' z and u hydrostatic",
       verify_saturated_column},
      {"pond-column",
       "two-phase soil: the loaded column under a pond of the load's depth "
       "(its drained top at the pond's pressure): u rises to the pond's hydrostatic pressure "
       "and sigma'_v returns to gamma' z",
       verify_pond_column},
      {"free-water-column",
       "two-phase soil under free water: the loaded column with the pond as a water body, "
       "its drained top at the water's pressure: u rises to it, sigma'_v returns to gamma' z, "
       "the water stays hydrostatic",
       verify_free_water_column},
      {"submerged-slope",
       "two-phase soil under free water of varying depth: a sloping surface drained at the "
       "water's pressure along it settles to the hydrostatic pore pressure of the water level",
       verify_submerged_slope},
      {"rainfall-column",
       "two-phase soil, unsaturated: steady rain on a Gardner column above "
       "a drained base; the pressure-head profile against the closed form and the FEM stage's "
       "steady seepage",
       verify_rainfall_column},
      {"charny-sph",
       "two-phase soil, unsaturated: steady seepage through a rectangular dam "
       "(isotropic and k_v = k_h / 4); the discharge against Charny's and the phreatic "
       "surface against the FEM stage's",
       verify_charny_sph},
      {"ogata-banks",
       "solute transport: a front advected and dispersed into a fixed porous medium "
       "(plain, with linear sorption, with first-order decay) against Ogata & Banks (1961)",
       verify_ogata_banks},
      {"henry",
       "density-dependent flow and transport: the steady saltwater wedge of the Henry problem "
       "(b = 0.1) against the semi-analytical Fourier-Galerkin solution",
       verify_henry},
      {"head-rise",
       "two-phase soil: the base of a consolidated column drained at a head that rises in time "
       "(a time series), the pore pressure's rise against Terzaghi's series",
       verify_head_rise},
      {"convection-onset",
       "solute transport: the onset of density-driven convection (Horton-Rogers-Lapwood), the "
       "growth and decay rates of the first mode against linear stability",
       verify_convection_onset},
      {"unsaturated-column",
       "solute transport in an unsaturated medium: rain on a column over a water table, the "
       "steady and the transient pressure head against Gardner's closed forms (Srivastava & Yeh "
       "1991) and the solute front against a flux inlet's (van Genuchten & Alves 1982)",
       verify_unsaturated_column},
      {"point-source",
       "solute transport: the steady plume of a continuous point source in a uniform flow "
       "with longitudinal and transverse dispersion against Wilson & Miller (1978)",
       verify_point_source},
  };
  return cases;
}

int run_verification(const std::string& name, const VerifyOptions& options) {
  std::filesystem::create_directories(options.output_dir);
  int status = 0;
  bool found = false;
  for (const auto& c : verification_cases()) {
    if (name != "all" && name != c.name) continue;
    found = true;
    core::Log::info("verify " + c.name + ": " + c.description);
    const int s = c.run(options);
    core::Log::info("verify " + c.name + (s == 0 ? ": target met" : ": target NOT met"));
    status = std::max(status, s);
  }
  if (!found) {
    std::string names;
    for (const auto& c : verification_cases()) names += " " + c.name;
    throw core::InputError("verify: unknown case '" + name + "'; cases are:" + names + " all");
  }
  if (options.plots) run_plot_script("plot_verification.py", options.output_dir);
  return status;
}

}  // namespace geohazard::pipelines
