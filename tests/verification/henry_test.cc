// The Henry problem in the transport module with the density-dependent flow
// (pipelines/verify/henry.cc): the steady wedge's 0.5 isochlor toe against the Fourier-Galerkin
// solution within 5 % at dp = 5 cm and closer than at 10 cm, its isochlors, the range of c,
// the solute balance and the steady state.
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
  // Measured: the toe 0.587 and 0.607 m from the sea against 0.624 m (6.0 and 2.7 %).
  EXPECT_LT(fine.toe_error, 0.05);
  EXPECT_LT(fine.toe_error, 0.7 * coarse.toe_error);
  // The isochlors 0.25 / 0.5 / 0.75 within 9.4 / 3.8 / 2.6 % of the toe distance at 5 cm.
  EXPECT_LT(fine.isochlor_error[0], 0.12);
  EXPECT_LT(fine.isochlor_error[1], 0.05);
  EXPECT_LT(fine.isochlor_error[2], 0.04);
  for (const auto* l : {&coarse, &fine}) {
    EXPECT_GE(l->c_min, 0.0);
    EXPECT_LE(l->c_max, 1.0);
    EXPECT_LT(l->balance_error, 1e-10);
    EXPECT_LT(l->steady_change, 1e-4);  // steady: the toe still within 1e-4 over the last tenth
  }
}

}  // namespace
