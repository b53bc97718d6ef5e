// The Henry problem in the transport module with the density-dependent flow
// (pipelines/verify/henry.cc): the steady wedge's 0.5 isochlor toe against the Fourier-Galerkin
// solution within 5 % at dp = 5 cm and closer than at 10 cm, its isochlors, the range of c,
// the solute balance and the steady state; and the transient wedge between two inland heads.
#include "pipelines/verify/henry.h"

#include <gtest/gtest.h>

#include "tests/verification/verify_test_support.h"

using namespace geohazard;

namespace {

TEST(Henry, TheWedgeConvergesOnTheFourierGalerkinSolution) {
  const auto options = testing_support::verify_options("henry");
  const auto reference = pipelines::henry_reference(0.264, 0.1, 2, 16, 32);
  const auto coarse = pipelines::run_henry_level(options, 0, false, reference);
  const auto fine = pipelines::run_henry_level(options, 1, false, reference);
  // Measured: the toe 0.599 and 0.618 m from the sea against 0.624 m (4.0 and 0.92 %; 6.0
  // and 2.7 % while the impermeable walls drove a flow along them in layered water).
  EXPECT_LT(fine.toe_error, 0.02);
  EXPECT_LT(fine.toe_error, 0.4 * coarse.toe_error);
  // The isochlors 0.25 / 0.5 / 0.75 within 5.9 / 2.4 / 2.6 % of the toe distance at 5 cm.
  EXPECT_LT(fine.isochlor_error[0], 0.08);
  EXPECT_LT(fine.isochlor_error[1], 0.035);
  EXPECT_LT(fine.isochlor_error[2], 0.035);
  for (const auto* l : {&coarse, &fine}) {
    EXPECT_GE(l->c_min, 0.0);
    EXPECT_LE(l->c_max, 1.0);
    EXPECT_LT(l->balance_error, 1e-10);
    EXPECT_LT(l->steady_change, 1e-4);  // steady: the toe still within 1e-4 over the last tenth
  }
}

}  // namespace

namespace {

TEST(HenryWedge, LoweringTheInlandHeadLetsTheWedgeInAndRaisingItPushesItBack) {
  // The inland face at a head: 1.036 m and 1.030 m (the sea's freshwater head is 1.025 m at the
  // base), each run to its steady state from fresh water; then one run with the head as a
  // time series, 1.036 m lowered to 1.030 m and raised back. Measured at dp = 10 cm: the toe
  // 0.354 and 0.476 m from the sea; after the changes c within 4.8e-5 and 8.8e-5 of the steady
  // states from rest.
  const auto w = pipelines::run_wedge_level(testing_support::verify_options("henry-wedge"), 0);
  EXPECT_GT(w.toe_b, w.toe_a + 0.05);
  EXPECT_NEAR(w.toe_b_from_a, w.toe_b, 1e-3 * w.toe_b);
  EXPECT_NEAR(w.toe_a_from_b, w.toe_a, 1e-3 * w.toe_a);
  EXPECT_LT(w.c_error_b, 1e-3);
  EXPECT_LT(w.c_error_a, 1e-3);
}

}  // namespace
