#pragma once
/// HDF5 checkpoints of the SPH stage: every checkpointed particle field in the current (cell-
/// sorted) order plus the loop counters, so that a restart continues bit for bit.

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "sph/particles.h"

namespace geohazard::sph {

/// Loop state saved beside the particles.
struct LoopState {
  double time = 0;            ///< t [s]
  std::int64_t step = 0;
  double dt = 0;              ///< time step of the next step [s]
  double initial_dt = 0;      ///< first time step [s] (dt-collapse warning)
  std::int64_t n_visual = 0;  ///< visual files written so far
  double next_visual = 0;     ///< time of the next visual file [s]
  double next_summary = 0;    ///< time of the next summary row [s]
  double next_probe = 0;      ///< time of the next probe row [s]
  std::int64_t n_removed = 0; ///< particles removed for leaving the domain
  std::int64_t n_put_back = 0; ///< particles put back on a wall surface (sph/wall_guard.h)
};

/// Writes the particle sets of a scene's bodies, each as datasets named prefix + "." + field
/// (the first body with an empty prefix: the datasets of a one-body scene are the field names).
void write_checkpoint(const std::string& path,
                      const std::vector<std::pair<std::string, const ParticleSet*>>& bodies,
                      const LoopState& loop, const std::string& scene_name);
void write_checkpoint(const std::string& path, const ParticleSet& particles,
                      const LoopState& loop, const std::string& scene_name);

/// Reads a checkpoint into the bodies' particle sets (which must have the scene's fields
/// allocated); throws InputError naming the file when it does not fit the scene.
LoopState read_checkpoint(const std::string& path,
                          const std::vector<std::pair<std::string, ParticleSet*>>& bodies);
LoopState read_checkpoint(const std::string& path, ParticleSet& particles);

/// The checkpoints of the same run written before path (state/checkpoint_NNNNNNNN.h5 with a
/// smaller step, in the same folder), newest first; none when path is not named like one.
std::vector<std::string> earlier_checkpoints(const std::string& path);

}  // namespace geohazard::sph
