// Terzaghi's consolidation with the two-phase mixture (sph.soil.pore_pressure = consolidating)
// at the two coarsest verification levels (dp = H/25 and H/50).
#include "pipelines/verify/terzaghi.h"

#include <gtest/gtest.h>

#include "verify_test_support.h"

using namespace geohazard::pipelines;

TEST(Terzaghi, TheSeriesGivesTheTabulatedDegreeAndIsochrones) {
  // ../shared/data/verification_cases.md: U = 0.3568, 0.5041, 0.7640, 0.9313 at T_v = 0.1, 0.2,
  // 0.5, 1.0; u/u0 at z/H = 0.25, 0.5, 0.75, 1.0 for T_v = 0.1, 0.2, 0.5.
  const double tv[4] = {0.1, 0.2, 0.5, 1.0};
  const double U[4] = {0.3568, 0.5041, 0.7640, 0.9313};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(terzaghi_degree(tv[k]), U[k], 1e-4) << tv[k];
  const double iso[3][4] = {{0.4238, 0.7357, 0.9013, 0.9493},
                            {0.3021, 0.5532, 0.7162, 0.7723},
                            {0.1419, 0.2622, 0.3426, 0.3708}};
  for (int k = 0; k < 3; ++k)
    for (int c = 0; c < 4; ++c)
      EXPECT_NEAR(terzaghi_excess(0.25 * (c + 1), tv[k]), iso[k][c], 1e-4) << tv[k] << " " << c;
}

TEST(Terzaghi, ALoadedColumnConsolidatesAsTerzaghisSeriesWithItsFlowSubStepped) {
  const auto options = geohazard::testing_support::verify_options("terzaghi");
  const TerzaghiLevel coarse = run_terzaghi_level(options, 0);
  const TerzaghiLevel fine = run_terzaghi_level(options, 1);
  for (const TerzaghiLevel* l : {&coarse, &fine}) {
    ASSERT_EQ(l->tv.size(), 4u);
    // The target for the isochrones: within 3 % of u0 at z/H = 0.25, 0.5, 0.75, 1 and
    // T_v = 0.1, 0.2, 0.5, 1 (measured 1.34 and 0.80 %).
    EXPECT_LT(l->isochrone_error, 0.03);
    // The degree of consolidation rises with T_v towards 1, from either measure.
    for (std::size_t k = 1; k < l->tv.size(); ++k) {
      EXPECT_GT(l->u_pore[k], l->u_pore[k - 1]);
      EXPECT_GT(l->u_settlement[k], l->u_settlement[k - 1]);
    }
    EXPECT_LT(l->u_pore.back(), 1.0);
  }
  // The flow takes as many sub-steps of the mechanical step as its stability needs: one at
  // dp = H/25, two at H/50 (the flow's limit falls with dp^2, the mechanical step with dp).
  EXPECT_GE(coarse.flow_substeps_max, 1.0);
  EXPECT_GE(fine.flow_substeps_max, 2.0);
  // The target for U(T_v), 2 %, from the pore pressure at dp = H/50 (measured 1.50 %;
  // 2.6 % before the flow's Laplacian was normalised on the lattice, which had slowed c_v by
  // 1.5 %, and the walls became ghosts that conserve the water). From the settlement 2.46 %
  // (its T_v = 0.1 point; 1.47 % at H/100): the column's own equilibrium on the SPH lattice
  // compresses it undrained by about 5e-7 in its first 0.2 s, an offset that does not fall
  // with dp. Bounded here at 3 %, so that a worse flow fails.
  EXPECT_LT(fine.degree_error, 0.02);
  EXPECT_LT(fine.settlement_error, 0.03);
}

TEST(SaturatedColumn, TheEffectiveStressIsTheBuoyantWeightAndThePorePressureStaysHydrostatic) {
  // The column unloaded with its water table at the drained top, 0.5 s at rest (dp = H/50):
  // u hydrostatic within 1 % of gamma_w H (measured 0.14 %), and sigma'_v = -gamma' z within
  // 2 % of the overburden gamma_sat z below the top three layers, the dry K0 column's bound
  // (measured 1.67 %; 3.3 % of gamma' z: the error is the SPH total stress's, which the
  // buoyant weight halves).
  const SaturatedColumnLevel l = run_saturated_column_level(
      geohazard::testing_support::verify_options("saturated-column"), 1);
  EXPECT_LT(l.pore_error, 0.01);
  EXPECT_LT(l.stress_error, 0.02);
  EXPECT_LT(l.max_speed, 1e-4);
}

TEST(PondColumn, UnderAPondThePorePressureRisesToThePondsAndTheEffectiveStressComesBack) {
  // The loaded column (q = 10 kPa, dp = H/25) from its undrained state at t = 0+ (u0 = 8.81
  // kPa), its drained top holding a pond's pressure u_s = q (sph.soil.surface_pore_pressure),
  // to T_v = 3: the excess pore pressure rises to u_s at every depth within 1 % of u_s
  // (measured 0.008 %; a top drained at 0 would leave it at 0, an error of 100 %), and
  // sigma'_v returns to the buoyant weight -gamma' z within the saturated column's 2 % of
  // gamma_sat z below the top three layers (measured 0.95 %).
  const PondColumnLevel l =
      run_pond_column_level(geohazard::testing_support::verify_options("pond-column"), 0);
  EXPECT_NEAR(l.u0, 8813.6, 0.1);
  EXPECT_LT(l.pond_error, 0.01);
  EXPECT_LT(l.stress_error, 0.02);
}

TEST(FreeWaterColumn, UnderAWaterBodyTheSoilDrainsAtTheWatersPressure) {
  // The pond column with the pond as water particles (1 m of water over the column at
  // dp = H/25): its weight q = rho_w g h_w loads the soil through the water:soil interaction, and
  // the drained top takes the water's own pressure p_b there. The settled state: u = gamma_w z +
  // p_b within 1 % of p_b at every depth (measured 0.03 %; a top drained at 0, as before, leaves
  // the excess at 0, an error of 100 %); within 2 % of the weight q (measured 0.93 %: the SPH
  // water at rest holds a pressure 0.9 % above its weight, the lattice term of the hydrostatic
  // tank); sigma'_v = -gamma' z below the top three layers within the saturated column's 2 %,
  // here of the total vertical stress q + gamma_sat z (measured 0.42 %): the error is one of
  // the total stress, whose load q is ten times the soil's weight above the fourth layer; the
  // water hydrostatic within the water-on-soil case's 2 % (measured 0.98 %).
  const FreeWaterColumnLevel l = run_free_water_column_level(
      geohazard::testing_support::verify_options("free-water-column"), 0);
  EXPECT_GT(l.wet_surface, 0);
  EXPECT_LT(l.own_pond_error, 0.01);
  EXPECT_LT(l.pond_error, 0.02);
  EXPECT_LT(l.stress_error, 0.02);
  EXPECT_LT(l.water_error, 0.02);
  EXPECT_NEAR(l.p_bottom / l.u_s, 1.0, 0.02);
}

TEST(SubmergedSlope, ASlopeUnderWaterDrainsAtTheWatersVaryingPressure) {
  // A consolidating soil whose surface falls from 0.6 to 0.3 m over 1 m, under still water to
  // z_w = 1 m (dp = 0.04 m), run for three drainage times of its deepest column: the drained
  // surface takes the water's pressure, whose head over the surface varies from 0.4 to 0.7 m,
  // and the pore pressure settles to one head z_w through the soil within 1 % (measured
  // 0.53 %). A surface drained at 0, the rule before the water body was taken, gives 67 %; one
  // uniform surface_pore_pressure cannot hold the two ends' heads at once.
  const SubmergedSlopeLevel l =
      run_submerged_slope_level(geohazard::testing_support::verify_options("submerged-slope"), 0);
  EXPECT_GT(l.wet_surface, 20);
  EXPECT_LT(l.head_error, 0.01);
}

TEST(HeadRise, ARisingHeadAtTheDrainedBaseSpreadsUpAsTerzaghisSeries) {
  // The base's head given as a time series, raised by 0.3 m at t1 = 0.05 H^2 / c_v; the top
  // impermeable. Measured at dp = H/25 and H/50: U within 2.3 and 1.2 %, the isochrones
  // within 4.0 and 1.6 % of gamma_w dH; before t1 the column's settling on the lattice moves u
  // by 4.1 and 1.6 % of gamma_w dH, and the head holds (a head that rose at t = 0 would move
  // it by all of gamma_w dH).
  const auto options = geohazard::testing_support::verify_options("head-rise");
  const HeadRiseLevel coarse = run_head_rise_level(options, 0);
  const HeadRiseLevel fine = run_head_rise_level(options, 1);
  for (const HeadRiseLevel* l : {&coarse, &fine}) {
    ASSERT_EQ(l->tv.size(), 4u);
    EXPECT_LT(l->before, 0.06);
    EXPECT_LT(l->isochrone_error, 0.05);
    for (std::size_t k = 1; k < l->tv.size(); ++k) EXPECT_GT(l->degree[k], l->degree[k - 1]);
  }
  // The targets for Terzaghi's case at the finer level: U within 2 %, the isochrones
  // within 3 %; and converging.
  EXPECT_LT(fine.degree_error, 0.02);
  EXPECT_LT(fine.isochrone_error, 0.03);
  EXPECT_LT(fine.degree_error, 0.7 * coarse.degree_error);
}
