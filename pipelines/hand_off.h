#pragma once
/// The hand-off between the stages of a scene: which scene keys a stage's saved state is made
/// from, and the check that a rerun from that state (`geohazard run SCENE --from coupling|sph`)
/// keeps every one of them. The state files carry the keys as their "scene keys" attribute
/// (fem/fem_state.h5 for the coupling, coupling/particles_t0.h5 for the SPH stage).

#include <nlohmann/json.hpp>
#include <string>

#include "core/parameters.h"

namespace geohazard::pipelines {

/// The keys the state that `stage` writes depends on, as {path: value}: for "fem" every fem.*
/// key and the SHA-256 of the mesh file (entry "fem.mesh sha256"); for "coupling" those, every
/// coupling.* key and the keys of other sections the seeding and the carried laws read
/// (sph.dimension, sph.dp, sph.soil.materials, geometry.tank).
nlohmann::ordered_json state_keys(const core::Parameters& prm, const std::string& stage,
                                  const std::string& mesh_file);

/// The state file a rerun from `from` ("coupling" or "sph") starts from, under output_dir.
std::string rerun_state_file(const std::string& output_dir, const std::string& from);

/// Checks that the scene keys now are those state_file was made from (its "scene keys"
/// attribute). Throws InputError naming the state file and the first key that differs (or that
/// only one side has), with both values and the stage to rerun from; or when the file is
/// missing, unreadable or holds no keys.
void check_rerun_state(const std::string& state_file, const nlohmann::ordered_json& now,
                       const std::string& from);

}  // namespace geohazard::pipelines
