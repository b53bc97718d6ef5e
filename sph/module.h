#pragma once
/// An SPH physics module: declares the fields it needs, computes derived particle state, adds its
/// pair interactions to the rates and states its stable time step. Modules are chosen by name in
/// the scene and dispatched once per step each, never per pair.

#include <array>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "sph/cell_grid.h"
#include "sph/kernels.h"
#include "sph/neighbour_list.h"
#include "sph/particles.h"

namespace geohazard::core {
class ParameterSchema;
class Parameters;
}  // namespace geohazard::core

namespace geohazard::sph {

/// What every module sees of the scene: discretisation and body force.
struct Environment {
  int dim = 2;
  KernelType kernel = KernelType::wendland_c2;
  double dp = 0.01;  ///< initial particle spacing Delta x [m]
  double h = 0.01;   ///< smoothing length [m]
  std::array<double, 3> gravity{{0, -9.81, 0}};  ///< body force per unit mass b [m/s2]
  double reference_depth = 1;  ///< largest fluid depth of the initial state [m] (sound speed)
  /// geometry.particle_file: the HDF5 file the moving particles come from, empty if none
  /// (the soil reads its initial stress there when it has no stress file of its own).
  std::string particle_file;
};

/// Calls f with the scene's kernel as a concrete type (WendlandC2<2>, CubicSpline<3>, ...): the one
/// place where the run-time kernel choice becomes the template argument of a pair loop.
template <typename F>
void with_kernel(const Environment& env, F&& f) {
  switch (env.kernel) {
    case KernelType::wendland_c2:
      env.dim == 2 ? f(WendlandC2<2>(env.h)) : f(WendlandC2<3>(env.h));
      break;
    case KernelType::cubic_spline:
      env.dim == 2 ? f(CubicSpline<2>(env.h)) : f(CubicSpline<3>(env.h));
      break;
  }
}

/// The environment of a scene from its sph.* keys (reference_depth stays at its default until
/// the geometry is filled).
Environment read_environment(const core::Parameters& prm);

class Module {
 public:
  virtual ~Module() = default;
  virtual const char* name() const = 0;
  /// Fields the module reads or writes beyond the ones every particle has.
  virtual std::vector<Field> fields() const = 0;
  /// Sets the initial state of the module's particles (e.g. density from a hydrostatic pressure).
  virtual void initialize(ParticleSet& particles) = 0;
  /// The time t [s] at the start of the step that follows (and at the start of the run or the
  /// restart): for boundary values that follow a time series.
  virtual void set_time(double /*t*/) {}
  /// Rates of the configuration variables (density; later stress) from the current positions
  /// and the half-step velocities: the first pass of a step.
  virtual void configuration_rates(ParticleSet& particles, const NeighbourList& neighbours) = 0;
  /// Advances the configuration variables by dt [s] with the rates of configuration_rates().
  virtual void update_configuration(ParticleSet& particles, double dt) = 0;
  /// Derived per-particle state from the configuration (pressure from density, wall values).
  virtual void prepare(ParticleSet& particles, const NeighbourList& neighbours) = 0;
  /// Writes the accelerations (without body force) of its particles: the second pass.
  virtual void interact(ParticleSet& particles, const NeighbourList& neighbours) = 0;
  /// Largest stable time step from the last interaction, before the CFL factor [s].
  virtual double stable_time_step(const ParticleSet& particles) const = 0;
  /// Resolved settings for run.json.
  virtual nlohmann::json report() const = 0;
  /// Speed above which the module's assumptions break (runaway watch) [m/s].
  virtual double speed_limit() const = 0;
  /// Bytes of the module's own per-particle work arrays (beyond the particle fields).
  virtual std::size_t bytes() const { return 0; }
  /// Checks the module's keys against its filled particles (with their wall fields) before the
  /// run writes anything; throws InputError naming the key.
  virtual void check_particles(const ParticleSet& /*particles*/) const {}
  /// Materials in the module's table: a particle's material index must lie below this.
  virtual int n_materials() const { return 1; }
  /// False for a module whose particles stand still (a fixed porous medium carrying a solute):
  /// the stage then neither moves them nor puts the body force on them.
  virtual bool moves() const { return true; }
  /// Columns the module adds to sph/summary.csv (each name with its unit), and their values
  /// at a row, appended to row in the same order.
  virtual std::vector<std::string> summary_columns() const { return {}; }
  virtual void summary_values(const ParticleSet& /*particles*/,
                              std::vector<double>& /*row*/) const {}
};

/// Declares the keys of every registered module.
void declare_module_parameters(core::ParameterSchema& schema);
/// Names of the registered modules, "|"-separated, for the scene's selection pattern.
std::string module_names();
/// The material table of a module by its scene name: names and rest densities [kg/m3] in
/// material-index order, read before the module is built (the particles are filled with them).
std::vector<std::pair<std::string, double>> module_materials(const std::string& name,
                                                             const core::Parameters& prm);
/// Creates a module by its scene name; throws std::invalid_argument for an unknown name.
std::unique_ptr<Module> create_module(const std::string& name, const core::Parameters& prm,
                                      const Environment& env);

}  // namespace geohazard::sph
