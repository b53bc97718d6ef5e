#pragma once
/// A scene: the stages it names and everything they declare. Building a Scene reads and checks
/// the whole file; nothing is written until run_scene() is called.

#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/parameters.h"

namespace geohazard::sph {
class SphStage;
}
namespace geohazard::fem_init {
class FemStage;
}
namespace geohazard::coupling {
class CouplingStage;
}

namespace geohazard::pipelines {

/// Every key any stage can read.
core::ParameterSchema scene_schema();

struct RunOptions {
  std::string output_dir;  ///< empty: out/<scene name>
  std::string restart_file;
  /// "coupling" or "sph": rerun from the saved state of the stage before it in output_dir
  /// (fem/fem_state.h5, coupling/particles_t0.h5), whose scene keys must not have changed;
  /// empty: every stage.
  std::string from;
  bool overwrite = false;
  int threads = 0;  ///< 0: OpenMP default
  bool progress = true;
  /// PNG plots of the runout and the deposit (scripts/plot_run.py) after a runout.
  bool plots = true;
};

class Scene {
 public:
  /// Reads and checks the scene; throws core::InputError.
  Scene(const std::string& file, const std::vector<std::string>& overrides);
  ~Scene();

  const core::Parameters& parameters() const { return prm_; }
  std::string name() const;
  std::vector<std::string> stages() const;
  /// "stage: modules; fields" lines that `geohazard check` prints.
  std::string describe() const;
  /// Whether the key at a dotted path belongs to a section the scene uses: scene.*, the fem.*
  /// keys with the fem stage, and with the sph stage sph.*, geometry.*, output.*, probes.* but
  /// of the module sections (sph.water, sph.soil, ...) only those of its modules.
  bool uses(const std::string& path) const;
  /// The sections (dotted) of the keys the scene uses, in declaration order.
  std::vector<std::string> used_sections() const;
  /// Refuses a --set (section.key=value) of a stage the scene does not have, and warns of one
  /// the scene does not use otherwise (a module it does not hold).
  void check_overrides(const std::vector<std::string>& overrides) const;
  /// Runs every stage; returns the process exit status. Throws InputError before anything is
  /// written when the output directory cannot be used.
  int run(const RunOptions& options);
  /// The SPH stage; after the coupling stage it is built only when run() reaches it (it starts
  /// from the particle file the coupling writes), so it is null before.
  sph::SphStage* sph_stage() { return sph_.get(); }
  fem_init::FemStage* fem_stage() { return fem_.get(); }
  coupling::CouplingStage* coupling_stage() { return coupling_.get(); }

 private:
  /// The at-rest check of the mapped state (coupling.at_rest_time > 0) into record; returns
  /// exit_numerical when it fails and the scene requires it (coupling.require_at_rest).
  int check_at_rest(const std::string& dir, nlohmann::ordered_json& record);

  core::Parameters prm_;
  std::unique_ptr<sph::SphStage> sph_;
  std::unique_ptr<fem_init::FemStage> fem_;
  std::unique_ptr<coupling::CouplingStage> coupling_;
  bool sph_after_coupling_ = false;  ///< the scene has an sph stage built from the coupling
  std::vector<std::string> carried_laws_;  ///< log lines: the FEM laws the SPH materials took
};

}  // namespace geohazard::pipelines
