// The string-keyed registry of SPH physics modules: adding a module is one line in each of the three lists.
#include <stdexcept>

#include "core/parameters.h"
#include "sph/module.h"
#include "sph/soil.h"
#include "sph/transport.h"
#include "sph/water.h"

namespace geohazard::sph {

void declare_module_parameters(core::ParameterSchema& schema) {
  WaterModule::declare_parameters(schema);
  SoilModule::declare_parameters(schema);
  TransportModule::declare_parameters(schema);
}

std::string module_names() { return "water|soil|transport"; }

std::vector<std::pair<std::string, double>> module_materials(const std::string& name,
                                                             const core::Parameters& prm) {
  if (name == "water") return {{"water", prm.real("sph.water.density")}};
  if (name == "soil") return SoilModule::material_densities(prm);
  if (name == "transport") return {{"medium", prm.real("sph.transport.fluid_density")}};
  throw std::invalid_argument("unknown SPH module '" + name + "'");
}

std::unique_ptr<Module> create_module(const std::string& name, const core::Parameters& prm,
                                      const Environment& env) {
  if (name == "water") return std::make_unique<WaterModule>(prm, env);
  if (name == "soil") return std::make_unique<SoilModule>(prm, env);
  if (name == "transport") return std::make_unique<TransportModule>(prm, env);
  throw std::invalid_argument("unknown SPH module '" + name + "'");
}

}  // namespace geohazard::sph
