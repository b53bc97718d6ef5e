#pragma once
/// The runout of the moving particles against where they started: what an engineer reads off a
/// landslide's deposit. Every measure is taken on columns of width dp along x from the
/// domain's lower x (in 3D a column spans the domain's width, so a count is a thickness only
/// in 2D; the vertical is the last coordinate), from the particles' positions and their
/// initial positions
/// (Field::initial_position, which the soil module carries and a checkpoint keeps):
///   - the deposit front and rear: the furthest particle of the furthest column (in +x and in
///     -x) that holds at least `thickness` particles, so a thin sheet is not the runout;
///   - the runout from the toe on each side: the deposit front now minus the front of the
///     initial body (+x), and the initial rear minus the rear now (-x);
///   - the moved volume: sum of m / rho over the particles displaced by more than dp;
///   - the mass outside the initial body: the particles that lie outside their column's initial
///     extent (its lowest and highest initial particle, widened by dp / 2), or in a column that
///     held none. For a body without overhangs (a slope, a mound, a column) this is the
///     material that left the place it filled.
/// The deposit profile (deposit_profile_csv) gives per column the ground (top of the wall
/// particles), the surface before and after, and the equivalent thickness before and after.

#include <cstddef>
#include <string>
#include <vector>

#include "sph/particles.h"

namespace geohazard::sph {

struct RunoutMeasures {
  double rear = 0;           ///< deposit rear now [m] (NaN without a thick column)
  double runout_plus = 0;    ///< deposit front now - initial deposit front [m]
  double runout_minus = 0;   ///< initial deposit rear - deposit rear now [m]
  double moved_volume = 0;   ///< volume of the particles displaced by more than dp [m^2/m in 2D]
  double mass_outside = 0;   ///< mass outside the initial body [kg/m in 2D]
  double mass = 0;           ///< mass of the moving particles measured [kg/m]
};

class Runout {
 public:
  /// Columns of width dp over [x_lower, x_upper]; thickness: particles that make a column part
  /// of the deposit.
  Runout(double x_lower, double x_upper, double dp, int thickness);

  /// The deposit front now over the moving particles of every set.
  double deposit_front(const std::vector<const ParticleSet*>& sets) const;
  /// The measures over the moving particles of the sets that carry Field::initial_position.
  RunoutMeasures measure(const std::vector<const ParticleSet*>& sets) const;

  /// The deposit profile as CSV, one row per column from the first to the last that holds a
  /// moving particle before or after: x of the column centre, ground (top wall particle + dp /
  /// 2; empty where no wall particle), surface before and after (top particle + dp / 2), and
  /// the equivalent thickness before and after (sum of m / rho over the column width).
  std::string deposit_profile_csv(const std::vector<const ParticleSet*>& sets) const;

  /// Whether any set carries initial positions (otherwise nothing is measured).
  static bool applies(const std::vector<const ParticleSet*>& sets);

 private:
  struct Columns {
    std::vector<std::size_t> count;
    std::vector<double> top, bottom, front, rear, volume;
  };
  std::size_t column(double x) const;
  Columns bin(const std::vector<const ParticleSet*>& sets, bool initial) const;
  double deposit_front(const Columns& c) const;
  double deposit_rear(const Columns& c) const;

  double x0_, dp_;
  std::size_t n_;
  int thickness_;
};

}  // namespace geohazard::sph
