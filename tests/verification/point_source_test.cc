// A continuous point source in a uniform flow (pipelines/verify/point_source.cc): the steady
// plume against Wilson & Miller (1978) with the source's wall images.
#include "pipelines/verify/point_source.h"

#include <gtest/gtest.h>

#include "tests/verification/verify_test_support.h"

using namespace geohazard;

namespace {

TEST(PointSource, ThePlumeConvergesBelowTwoPercentAwayFromTheSource) {
  const auto options = testing_support::verify_options("point-source");
  const auto coarse = pipelines::run_point_source_level(options, 1);
  const auto fine = pipelines::run_point_source_level(options, 2);
  // Measured: 2.4 % at dp = 2.5 mm and 0.35 % at 1.25 mm (10.3 % at 5 mm).
  EXPECT_LT(fine.l2_error, 0.02);
  EXPECT_LT(fine.l2_error, coarse.l2_error / 3);
  EXPECT_LT(fine.centre_error, 0.03);
  for (const auto* l : {&coarse, &fine}) {
    EXPECT_GE(l->c_min, 0.0);
    EXPECT_LT(l->balance_error, 1e-12);
    EXPECT_LT(l->steady_change, 1e-3);
  }
}

}  // namespace
