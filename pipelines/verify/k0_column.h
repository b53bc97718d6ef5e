#pragma once
/// K0 column: a laterally confined elastic column loaded by gravity and brought to rest by
/// damping. Closed form (shared verification_cases.md): sigma_v = -rho g d, sigma_h = K0 sigma_v
/// with K0 = nu / (1 - nu), settlement u(y) = rho g (H y - y^2 / 2) / M.

#include <vector>

#include "pipelines/verify/verification.h"

namespace geohazard::pipelines {

struct K0Level {
  LevelResult result;          ///< error: max of the two stress errors below
  double vertical_error = 0;   ///< max |sigma_yy + rho g d| / (rho g d), d > 3 dp
  double horizontal_error = 0; ///< max |sigma_xx - K0 sigma_v| / (K0 rho g d), d > 3 dp
  double out_of_plane_error = 0;  ///< max |sigma_zz - nu (sigma_xx + sigma_yy)| / (K0 rho g d)
  double settlement_error = 0; ///< |u_top| / u_gravity (top-layer mean; K0 start: u = 0)
  double max_speed = 0;        ///< at the end [m/s]
  double dt = 0;               ///< first time step [s]
  /// Per particle layer from the top (depth d = (k + 1/2) dp): the largest |relative error| of
  /// sigma_h and of sigma_v in the two columns next to the side walls and in the columns
  /// between them (the profile behind the maxima above).
  struct Layer {
    double depth_over_dp = 0;
    double horizontal_wall = 0, horizontal_centre = 0;
    double vertical_wall = 0, vertical_centre = 0;
  };
  std::vector<Layer> profile;
};

/// Runs level k (dp = 0.05 m / 2^k) of pipelines/scenes/k0-column.prm.
K0Level run_k0_level(const VerifyOptions& options, int level);

/// Two-layer K0 column (pipelines/scenes/k0-layers.prm): the same column as a cover over a
/// fill of another density and Poisson ratio, one soil body with two materials. Closed form:
/// sigma_v = -g (rho_1 min(d, H_1) + rho_2 max(d - H_1, 0)), sigma_h = K0 sigma_v with the K0
/// of each layer. Errors relative to the local closed form, below the top three layers.
struct K0LayersLevel {
  LevelResult result;  ///< error: the largest in-layer error below
  /// Per layer (0 cover, 1 fill), more than two spacings from the interface: max relative error.
  double vertical_error[2] = {0, 0}, horizontal_error[2] = {0, 0};
  /// Within two spacings of the interface, where the kernel straddles the jump of K0 and rho.
  double interface_vertical_error = 0, interface_horizontal_error = 0;
  double initial_error = 0;  ///< the K0 state as built against the closed form (overburden sum)
  double max_speed = 0;      ///< at the end [m/s]
};

/// Runs level k (dp = 0.05 m / 2^k) of pipelines/scenes/k0-layers.prm.
K0LayersLevel run_k0_layers_level(const VerifyOptions& options, int level);

}  // namespace geohazard::pipelines
