#pragma once
/// Steady seepage through a rectangular dam in the two-phase SPH soil
/// (pipelines/scenes/charny-dam-sph.prm): the discharge against Charny's exact
/// q = k_h (h1^2 - h2^2) / (2 L), and the phreatic surface against the FEM stage's steady
/// seepage of the same dam (pipelines/scenes/charny-dam.prm on charny_dam_short.geo): the two
/// stages cross-checked.

#include <array>
#include <vector>

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

struct CharnySphLevel {
  LevelResult result;          ///< error: |q_in / q_Charny - 1|
  double q_in = 0;             ///< through the upstream face at the end [m2/s]
  double q_charny = 0;         ///< k_h (h1^2 - h2^2) / (2 L) [m2/s]
  double imbalance = 0;        ///< |q_in - q_out| / q_Charny: how steady it is [-]
  double face_share = 0;       ///< the seepage face's share of q_out [-]
  double exit_height = 0;      ///< of the phreatic surface at the downstream face [m]
  double fem_exit_height = 0;  ///< the FEM stage's [m]
  double fem_face_share = 0;   ///< the FEM stage's seepage face share of q [-]
  double line_difference = 0;  ///< max |y - y_FEM| / h1 of the phreatic surface [-]
  double line_rms = 0;         ///< its root mean square over the particle columns [-]
  double flow_substeps = 0;    ///< flow sub-steps per mechanical step, mean
  /// The phreatic surface: where u crosses 0 going up each column of particles (x, y) [m].
  std::vector<std::array<double, 2>> surface;
};

/// max and rms over the points of surface of |y - y_line(x)| / h1 (h1 = 10 m), the line
/// interpolated linearly (points outside its x range left out).
std::array<double, 2> phreatic_difference(const std::vector<std::array<double, 2>>& surface,
                                          const std::vector<std::array<double, 2>>& line);

/// The FEM stage's steady seepage of the dam at fem.refinements 2 (0.125 m cells).
struct CharnyFem {
  std::vector<std::array<double, 2>> line;  ///< the phreatic line's points (x, y), by x [m]
  double exit_height = 0;                   ///< [m]
  double face_share = 0;                    ///< of the seepage face in q [-]
};

/// The FEM reference of the dam with k_v = anisotropy k_h.
CharnyFem charny_fem(const VerifyOptions& options, double anisotropy);

/// Runs level k (dp = 0.5 m / 2^k) of the dam with k_v = anisotropy k_h against the FEM's.
CharnySphLevel run_charny_sph_level(const VerifyOptions& options, int level, double anisotropy,
                                    const CharnyFem& fem);

}  // namespace geohazard::pipelines
