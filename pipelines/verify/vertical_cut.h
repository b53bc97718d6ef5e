#pragma once
/// Vertical cut in undrained clay (phi = 0): the critical height of an unsupported vertical cut
/// is H_c = 3.83 c_u / gamma (Fellenius toe circle; limit-analysis bounds 3.83-4 quoted in the
/// shared verification_cases.md). A cut at 0.8 H_c must stand and one at 1.2 H_c must fail.
/// The scene (pipelines/scenes/vertical-cut.prm) keeps the
/// height H = 1 m and gamma = rho g; the driver sets c_u = gamma H / (3.83 r) for r = H / H_c.

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

/// One cut height at one resolution.
struct CutRun {
  double ratio = 0;               ///< H / H_c [-]
  double cohesion = 0;            ///< undrained strength c_u [Pa]
  double crest_displacement = 0;  ///< |u| of the crest particle at the end, over H [-]
  double max_displacement = 0;    ///< largest |u| of any soil particle at the end, over H [-]
  double final_ke = 0;            ///< kinetic energy at the end [J/m]
  double peak_ke = 0;             ///< largest kinetic energy of the run [J/m]
  bool stands = false;            ///< crest displacement below the criterion
  long steps = 0;
  double wall_seconds = 0;    ///< [s]
  std::size_t particles = 0;  ///< soil and wall
};

/// Criterion: a cut stands when its crest has moved less than 5 % of H after the 1.5 s of the
/// scene (about 5 free-fall times sqrt(H / g)), and has failed when it moved more than 10 % of H.
constexpr double cut_stands_below = 0.05;
constexpr double cut_fails_above = 0.10;

struct VerticalCutLevel {
  LevelResult result;  ///< error: crest displacement / H of the 0.8 H_c cut; passed: 0.8 stands
                       ///< (below 5 %) and 1.2 fails (above 10 %)
  CutRun low, high;    ///< the 0.8 H_c and 1.2 H_c cuts
  double dt = 0;       ///< first time step [s]
};

/// Runs level k (dp = 0.04 m / 2^k) of the vertical cut at 0.8 and 1.2 H_c, with overrides.
VerticalCutLevel run_vertical_cut_level(const VerifyOptions& options, int level,
                                        const std::vector<std::string>& overrides = {});

}  // namespace geohazard::pipelines
