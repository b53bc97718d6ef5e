// Ogata & Banks (1961) in the transport module (pipelines/verify/ogata_banks.cc): the front
// against the closed form at three spacings, plain, with sorption and with decay; the solute
// conserved, and c within [0, 1] (the dispersion weight is positive for flow along the lattice);
// and the plain case with its flow from heads at the two faces (flow = darcy).
#include "pipelines/verify/ogata_banks.h"

#include <gtest/gtest.h>

#include <cmath>

#include "tests/verification/verify_test_support.h"

using namespace geohazard;

namespace {

class OgataBanksVariants : public ::testing::TestWithParam<pipelines::OgataBanksVariant> {};

TEST_P(OgataBanksVariants, ConvergesBelowOnePercentAndConservesTheSolute) {
  const auto options = testing_support::verify_options("ogata-banks");
  double previous = 1e300;
  for (int level = 0; level < 3; ++level) {
    const auto l = pipelines::run_ogata_banks_level(options, level, GetParam());
    // Measured (plain / sorption / decay): 0.83 / 1.02 / 0.36 % at dp = 1 cm, 0.31 / 0.44 /
    // 0.16 % at 5 mm and 0.090 / 0.14 / 0.051 % at 2.5 mm.
    EXPECT_LT(l.l2_error, previous / 2) << l.variant << " level " << level;
    previous = l.l2_error;
    if (level == 2) {
      EXPECT_LT(l.l2_error, 0.01) << l.variant;
    }
    // The solute that came in is in the medium, less what left and decayed.
    EXPECT_LT(l.balance_error, 1e-12) << l.variant << " level " << level;
    EXPECT_LT(l.wall_exchange, 1e-12) << l.variant << " level " << level;
    EXPECT_GE(l.c_min, 0.0) << l.variant << " level " << level;
    // The flow from two heads is the uniform flux to round-off (measured 4e-11).
    if (GetParam() == pipelines::OgataBanksVariant::darcy) {
      EXPECT_LT(l.flux_error, 1e-8) << "level " << level;
      EXPECT_LT(l.head_error, 1e-8) << "level " << level;  // and the head linear
    }
    EXPECT_LE(l.c_max, 1.0) << l.variant << " level " << level;
  }
}

INSTANTIATE_TEST_SUITE_P(Transport, OgataBanksVariants,
                         ::testing::Values(pipelines::OgataBanksVariant::plain,
                                           pipelines::OgataBanksVariant::sorption,
                                           pipelines::OgataBanksVariant::decay,
                                           pipelines::OgataBanksVariant::darcy));

}  // namespace

namespace {

TEST(TransportStiff, StaysWithinItsRangeAtGridPecletNumbersUpTo100) {
  // The stiff cases: v dp / D = 1, 10, 100 at dp = 2.5 mm. Measured: c within [0,
  // 1.00001]; the L2 error 0.37, 2.9 and 8.2 % (the limiter's numerical dispersion of a front
  // a few particles wide).
  const auto cases =
      pipelines::run_peclet_cases(testing_support::verify_options("ogata-banks-peclet"));
  ASSERT_EQ(cases.size(), 3u);
  for (const auto& l : cases) {
    EXPECT_GE(l.c_min, -1e-3);
    EXPECT_LE(l.c_max, 1 + 1e-3);
    EXPECT_LT(l.balance_error, 1e-12);
  }
  EXPECT_LT(cases[0].l2_error, 0.01);
  EXPECT_LT(cases[1].l2_error, 0.05);
  EXPECT_LT(cases[2].l2_error, 0.15);
}

}  // namespace
