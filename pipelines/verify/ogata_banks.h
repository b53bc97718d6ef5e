#pragma once
/// Ogata & Banks (1961): one-dimensional advection-dispersion from a face held at c_0 into a
/// fixed porous medium (pipelines/scenes/ogata-banks.prm, the transport module), plain, with
/// linear sorption and with first-order decay, against the closed form.

#include <string>
#include <vector>

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

/// c / c_0 at x [m] and t [s] for the pore velocity v [m/s], the dispersion D [m2/s], the
/// retardation R [-] and the decay rate lambda [1/s] of the dissolved and the sorbed solute
/// (van Genuchten & Alves 1982; lambda = 0 and R = 1 is Ogata & Banks):
///   with v' = v / R, D' = D / R, u = v' sqrt(1 + 4 lambda D' / v'^2),
///   c / c_0 = 1/2 exp((v' - u) x / (2 D')) erfc((x - u t) / (2 sqrt(D' t)))
///           + 1/2 exp((v' + u) x / (2 D')) erfc((x + u t) / (2 sqrt(D' t))),
/// the second term through erfcx, so that it does not overflow at large Peclet numbers.
double ogata_banks(double x, double t, double v, double D, double R = 1, double lambda = 0);

/// The scaled complementary error function exp(z^2) erfc(z), z >= 0.
double erfcx(double z);

/// The variants of the case: the uniform flux of the scene, plain, with sorption and with
/// decay; and the plain case with its flux from heads at the two faces (flow = darcy).
enum class OgataBanksVariant { plain, sorption, decay, darcy };

struct OgataBanksLevel {
  LevelResult result;           ///< error: the L2 error below
  std::string variant;          ///< plain, sorption, decay
  double l2_error = 0;          ///< ||c - c_exact||_2 / ||c_exact||_2 over the medium's particles
  double max_error = 0;         ///< max |c - c_exact| [-]
  double c_min = 0, c_max = 0;  ///< the range of c [-]
  /// |M(t) - M(0) - (in - out - decayed)| / in: the solute balance [-]
  double balance_error = 0;
  double wall_exchange = 0;         ///< net solute exchanged with the impermeable walls / in [-]
  int substeps = 0;                 ///< most sub-steps in a step
  double head_error = 0;            ///< max |h - h_exact| / (q L / K), the head linear (darcy) [-]
  double flux_error = 0;            ///< max |q - q_scene| / |q_scene| over the medium (darcy) [-]
  std::vector<double> x, c, exact;  ///< the profile along the strip's middle row
};

/// Runs level k (dp = 0.01 m / 2^k) of the variant; dispersion, if positive, replaces the
/// scene's D [m2/s].
OgataBanksLevel run_ogata_banks_level(const VerifyOptions& options, int level,
                                      OgataBanksVariant variant, double dispersion = 0);

/// The stiff cases of the transport: the plain front at dp = 2.5 mm with D set for the grid
/// Peclet numbers v dp / D = 1, 10 and 100.
std::vector<OgataBanksLevel> run_peclet_cases(const VerifyOptions& options);

}  // namespace geohazard::pipelines
