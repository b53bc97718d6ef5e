#pragma once
/// A soil block on a 30 degree incline (pipelines/scenes/soil-incline.prm): an elastic block on a
/// wall line with Coulomb friction at its base slides with the rigid block's acceleration
/// g (sin 30 - cos 30 tan delta) for delta = 20 degrees and holds for delta = 35.

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

struct InclineRun {
  LevelResult result;  ///< error: |a - expected| / expected, or (holding) the final speed over
                       ///< the 20-degree block's
  double delta_deg = 0;
  double acceleration = 0;  ///< measured along the slope, downhill positive [m/s2]
  double expected = 0;      ///< g (sin 30 - cos 30 tan delta), 0 when the block holds [m/s2]
  double final_speed = 0;   ///< mean speed along the slope at the end [m/s]
};

/// Runs level k (dp = 0.02 m / 2^k) with the basal friction angle delta [deg].
InclineRun run_soil_incline(const VerifyOptions& options, int level, double delta_deg);

}  // namespace geohazard::pipelines
