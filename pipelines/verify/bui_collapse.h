#pragma once
/// Bui et al. (2008) collapse of a non-cohesive column (aluminium bars), Drucker-Prager in plane
/// strain. Reference (shared verification_cases.md, marked "check"): the measured final toe near
/// 0.30-0.35 m from the wall; the upper-left part of the column stays at its full height; the
/// failure line runs near 45 + phi/2 degrees from horizontal.

#include <vector>

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

struct BuiLevel {
  LevelResult result;        ///< error: |toe - 0.325 m| / 0.325 m
  double toe = 0;            ///< final toe: largest x of the soil plus dp/2 [m]
  double wall_height = 0;    ///< final height of the soil at the wall (x < 0.02 m) plus dp/2 [m]
  double failure_angle = 0;  ///< angle of the failure line from horizontal [deg]
  double dt = 0;             ///< first time step [s]
  /// Final free surface: highest soil (plus dp/2) in each 0.01 m bin from the wall, 0 where the
  /// bin is empty [m]; bin k covers [0.01 k, 0.01 (k + 1)).
  std::vector<double> profile;
};

constexpr double bui_profile_bin = 0.01;  ///< width of the profile bins [m]
constexpr int bui_profile_bins = 50;      ///< bins over the 0.5 m tank

/// Runs level k (dp = 0.004 m / 2^k) of pipelines/scenes/bui-collapse.prm with overrides.
BuiLevel run_bui_level(const VerifyOptions& options, int level,
                       const std::vector<std::string>& overrides = {});

}  // namespace geohazard::pipelines
