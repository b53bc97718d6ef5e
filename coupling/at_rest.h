#pragma once
/// The at-rest check of a mapped state: the particles the coupling seeded, run in SPH under
/// gravity with the scene's own strength (no trigger) for a settling time, must stay put. Its
/// measures go to run.json; a scene may require it to pass before the runout starts.

#include <nlohmann/json.hpp>
#include <string>

#include "coupling/seeding.h"

namespace geohazard::core {
class Parameters;
}
namespace geohazard::sph {
class ParticleSet;
}

namespace geohazard::coupling {

struct AtRestResult {
  double time = 0;            ///< settling time run [s]
  /// Largest |sigma'(t) - sigma'(0)| over the components of the effective stress (sigma + u I
  /// where the soil carries a pore pressure u), relative to the particle's own initial total
  /// |sigma_v| = |sigma'_v - u| (the load the state carries: its weight, the water in its pores
  /// and any free water above), among particles deeper than three spacings below the top of
  /// their column (the kernel is truncated above) [-]. A dry state has sigma = sigma'.
  double stress_drift = 0;
  double median_drift = 0;    ///< the median of the same per-particle drift [-]
  /// The largest drift relative to the initial effective |sigma'_v| instead (the same as
  /// stress_drift for a dry state; larger in a submerged one, where sigma'_v is the buoyant
  /// weight only) [-].
  double effective_drift = 0;
  double water_speed_ratio = 0;  ///< largest speed of a free-water body over sqrt(g H) [-]
  double speed_ratio = 0;     ///< largest speed at the end over sqrt(g H), H the body's height [-]
  double max_displacement = 0;  ///< [m]
  long particle = -1;           ///< id of the particle with the largest drift
  double x = 0, y = 0;          ///< its initial position [m]
  nlohmann::ordered_json record() const;
};

/// The measures of AtRestResult (time left 0) of the particles ps (ids = indices of seeded)
/// against their seeded state, for spacing dp [m] and gravity g [m/s^2].
AtRestResult measure_at_rest(const SeededParticles& seeded, const sph::ParticleSet& ps, double dp,
                             double g);
/// The largest speed over sqrt(g H) of the free water ps (a water body beside the mapped soil,
/// H the height of the mapped body from its particles seeded) [-].
double water_speed_ratio(const SeededParticles& seeded, const sph::ParticleSet& ps, double dp,
                         double g);

/// Runs the mapped particles (the scene's particle file, already written) for time [s] in SPH
/// with strength_factor 1, no residual zone and viscous damping C_d [1/s] (0 keeps the
/// scene's), writing its files to output_dir (its own sph/ below). prm is the scene with geometry.particle_file set.
AtRestResult check_at_rest(const core::Parameters& prm, const SeededParticles& seeded,
                           const std::string& output_dir, double time, double damping);

}  // namespace geohazard::coupling
