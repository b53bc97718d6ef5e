#pragma once
/// The coupling stage: seeds SPH particles in the FEM state's cells of the moving materials and
/// maps the fields onto them (coupling/seeding.h), then writes the particle file the SPH stage
/// starts from (coupling/particles_t0.h5: position, material, stress, mass, pore_pressure,
/// plastic_strain) and its ParaView view (coupling/particles_t0.vtp). Reads only
/// fem/fem_state.h5 and the scene.
/// Root attributes of the particle file: "source" (the FEM state), "scene keys" (JSON of the
/// keys it is made from, pipelines/hand_off.h), "strength factor" (the trigger's, 0: the
/// scene's own) and "ground lines" (as geometry.wall_lines).

#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "coupling/seeding.h"

namespace geohazard::core {
class ParameterSchema;
class Parameters;
}  // namespace geohazard::core

namespace geohazard::coupling {

class CouplingStage {
 public:
  /// Declares coupling.*.
  static void declare_parameters(core::ParameterSchema& schema);
  /// Reads and checks the keys; throws InputError naming the key.
  explicit CouplingStage(const core::Parameters& prm);

  /// Maps output_dir/fem/fem_state.h5 into output_dir/coupling/; returns the record for run.json
  /// (particles and mass per material against the FEM mass). Throws InputError naming the file
  /// or key when a moving material is missing from the state or holds no lattice point.
  nlohmann::ordered_json run(const std::string& output_dir);

  /// Carries the law of each moving material from fem.materials into its SPH soil material
  /// (sph.soil.NAME, or sph.soil with one material): density, Young's modulus, Poisson's ratio
  /// and, for a plastic FEM law, the model, c', phi', psi (and the Drucker-Prager match and
  /// tension cut-off). The keys only SPH has (softening, residual strength, wall friction,
  /// artificial stress) stay the scene's. A carried key the scene sets to another value than
  /// its default is an InputError naming it. Returns one log line per material.
  std::vector<std::string> carry_laws(core::Parameters& prm,
                                      const core::ParameterSchema& schema) const;

  /// The scene keys the particle file is made from (JSON), written into it by run().
  void set_state_keys(const std::string& json) { state_keys_ = json; }
  /// Takes what the SPH stage needs from the coupling (the trigger's strength factor and the
  /// ground lines) from output_dir's particle file that an earlier run() wrote, for a rerun
  /// from the SPH stage; the particles stay in the file. Throws InputError naming the file.
  void restore(const std::string& output_dir);

  /// The strength factor of the runout that the last run() set from the FEM factor of safety
  /// (coupling.trigger_fos_multiple), 0 when the scene gives its own.
  double trigger_strength_factor() const { return strength_factor_; }

  /// The particle file run() writes under output_dir.
  static std::string particle_file(const std::string& output_dir);
  /// The particles of the last run().
  const SeededParticles& particles() const { return particles_; }
  /// The ground lines of the last run() from the rigid materials (coupling/seeding.h:
  /// ground_lines), as the value of geometry.wall_lines ("x0,y0,x1,y1,...; ..."), empty if none.
  std::string wall_lines() const;

 private:
  std::string scene_file_;
  std::string state_keys_;
  std::vector<std::string> moving_;        ///< FEM material names of the moving body
  std::vector<std::string> rigid_;         ///< FEM material names of the rigid ground
  std::map<std::string, double> density_;  ///< FEM bulk density by material name [kg/m3]
  std::map<std::string, std::map<std::string, std::string>> laws_;  ///< carried SPH keys by name
  std::vector<std::string> sph_materials_; ///< sph.soil.materials (empty: one material)
  double dp_;
  double fos_multiple_ = 0;     ///< coupling.trigger_fos_multiple [-]
  double strength_factor_ = 0;  ///< set by run() from the factor of safety [-]
  std::array<double, 2> origin_;
  SeededParticles particles_;
  std::vector<std::vector<double>> ground_;  ///< polylines x0, y0, x1, y1, ... [m]
};

}  // namespace geohazard::coupling
