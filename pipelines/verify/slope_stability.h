#pragma once
/// Griffiths & Lane (1999), Example 1 (verification_cases.md): the factor of safety of a
/// homogeneous 2:1 slope, H = 10 m, c'/(gamma H) = 0.05, phi' = 20 deg, psi = 0, by strength
/// reduction on c' and tan(phi'). Published: 1.4 (Bishop & Morgenstern charts: 1.38).

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

struct SlopeLevel {
  int level = 0;
  double element_size = 0;  ///< gmsh element size [m]
  std::size_t cells = 0;
  std::size_t dofs = 0;
  double wall_seconds = 0;  ///< geostatic loading and strength reduction [s]
  double fos = 0;           ///< middle of the final bracket [-]
  double stable_factor = 0, failed_factor = 0;
  bool bracketed = false;
  double error = 0;         ///< |FoS - 1.4|
};

/// Level k: element size 2 m / sqrt(2)^k (degree 2).
SlopeLevel run_fem_slope_level(const VerifyOptions& options, int level);

}  // namespace geohazard::pipelines
