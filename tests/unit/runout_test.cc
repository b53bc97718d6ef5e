// The runout measures of sph/runout.h on particles placed by hand: a 4 x 4 block at dp = 1 m
// whose last column slides 5 m in +x, one particle thrown alone to -x, one lifted off the top
// and one nudged inside the body; every figure follows by counting.
#include "sph/runout.h"

#include <gtest/gtest.h>

#include <cmath>
#include <sstream>
#include <string>
#include <vector>

using namespace geohazard::sph;

namespace {
constexpr double rho = 1000, dp = 1;

/// The block of columns x = 0.5 .. 3.5 and rows y = 0.5 .. 3.5, each particle of mass rho dp^2,
/// with a floor of wall particles at y = -0.5 under x = -9.5 .. 19.5.
ParticleSet block() {
  ParticleSet ps(2);
  ps.require(Field::initial_position);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      const double x[2] = {0.5 + i, 0.5 + j};
      ps.add(x, Kind::fluid, 0, rho * dp * dp, rho);
    }
  for (int i = -10; i < 20; ++i) {
    const double x[2] = {0.5 + i, -0.5};
    ps.add(x, Kind::wall, 0, rho * dp * dp, rho);
  }
  std::copy_n(ps.data(Field::position), 2 * ps.size(), ps.data(Field::initial_position));
  return ps;
}

double& x_of(ParticleSet& ps, int i, int j, int d) {
  return ps.data(Field::position)[2 * (4 * i + j) + d];
}
}  // namespace

TEST(Runout, MeasuresTheDepositAgainstTheInitialBodyByCounting) {
  ParticleSet ps = block();
  const Runout runout(-10, 20, dp, 2);
  const std::vector<const ParticleSet*> sets = {&ps};
  // At rest: no runout, nothing moved or outside.
  RunoutMeasures r = runout.measure(sets);
  EXPECT_DOUBLE_EQ(r.runout_plus, 0);
  EXPECT_DOUBLE_EQ(r.runout_minus, 0);
  EXPECT_DOUBLE_EQ(r.moved_volume, 0);
  EXPECT_DOUBLE_EQ(r.mass_outside, 0);
  EXPECT_DOUBLE_EQ(r.mass, 16 * rho);

  for (int j = 0; j < 4; ++j) x_of(ps, 3, j, 0) += 5;  // the last column slides to x = 8.5
  x_of(ps, 0, 3, 0) = -3.5;                             // one particle alone at x = -3.5
  x_of(ps, 0, 3, 1) = 0.5;
  x_of(ps, 1, 3, 1) += 0.9;  // lifted 0.9 dp: moved less than dp, but above the top + dp / 2
  x_of(ps, 2, 1, 0) += 0.3;  // nudged inside the body: neither moved nor outside
  r = runout.measure(sets);
  // The front of the deposit (columns at least two particles thick) went from 3.5 to 8.5; the
  // single particle at -3.5 is not the deposit, whose rear stays at 0.5.
  EXPECT_DOUBLE_EQ(r.runout_plus, 5);
  EXPECT_DOUBLE_EQ(r.runout_minus, 0);
  EXPECT_DOUBLE_EQ(r.rear, 0.5);
  // Moved by more than dp: the four of the column and the lone one.
  EXPECT_DOUBLE_EQ(r.moved_volume, 5 * dp * dp);
  // Outside: the column (no particle there before), the lone one and the lifted one.
  EXPECT_DOUBLE_EQ(r.mass_outside, 6 * rho);
  EXPECT_DOUBLE_EQ(runout.deposit_front(sets), 8.5);

  // Two particles at -3.5 make a deposit there: the rear runs out by 4 m.
  x_of(ps, 1, 3, 0) = -3.5;
  x_of(ps, 1, 3, 1) = 1.5;
  EXPECT_DOUBLE_EQ(runout.measure(sets).runout_minus, 4);
}

TEST(Runout, TheDepositProfileGivesGroundSurfacesAndThicknessPerColumn) {
  ParticleSet ps = block();
  for (int j = 0; j < 4; ++j) x_of(ps, 3, j, 0) += 5;
  const Runout runout(-10, 20, dp, 2);
  std::istringstream csv(runout.deposit_profile_csv({&ps}));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line,
            "x [m],ground [m],surface before [m],surface after [m],thickness before [m],"
            "thickness after [m]");
  std::vector<std::string> rows;
  while (std::getline(csv, line)) rows.push_back(line);
  // From the first column holding a particle before (x = 0.5) to the last after (x = 8.5).
  ASSERT_EQ(rows.size(), 9u);
  EXPECT_EQ(rows.front(), "0.5,0,4,4,4,4");
  EXPECT_EQ(rows[3], "3.5,0,4,,4,0");   // emptied: no surface after
  EXPECT_EQ(rows[5], "5.5,0,,,0,0");    // between: ground only
  EXPECT_EQ(rows.back(), "8.5,0,,4,0,4");
}
