// The field-scale transport scenes: saltwater intrusion into a coastal aquifer and a leachate
// plume under a dumpsite, run at a coarse spacing, against the closed forms that bound them and
// the solute balance.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "sph/sph_stage.h"
#include "verify_test_support.h"

using namespace geohazard::pipelines;

namespace {
/// Index of the summary column whose name starts with prefix.
std::size_t column(const CaseRun& run, const std::string& prefix) {
  for (std::size_t k = 0; k < run.summary_columns.size(); ++k)
    if (run.summary_columns[k].rfind(prefix, 0) == 0) return k;
  ADD_FAILURE() << "no summary column " << prefix;
  return 0;
}

double balance(const CaseRun& run, const std::string& key) {
  return run.scene->sph_stage()->module(0).report()["solute balance"][key].get<double>();
}
}  // namespace

TEST(CoastalAquifer, TheWedgeComesToRestSeawardOfTheSharpInterfaceToe) {
  const auto options = geohazard::testing_support::verify_options("coastal-aquifer");
  const CaseRun run = run_case(options, options.scenes_dir + "/coastal-aquifer.prm",
                               {"sph.dp=4", "sph.end_time=1.89e8"}, "coastal-aquifer-dp4");
  const auto& last = run.summary.back();
  const std::size_t toe = column(run, "plume x min"), solute = column(run, "solute");
  // The sharp-interface toe of a confined aquifer of thickness d fed with q per metre of coast
  // (Strack 1976): L = K (rho_s / rho_0 - 1) d^2 / (2 q) = 60.2 m from the sea at x = 200 m.
  // Dispersion mixes the wedge and draws its 0.5 isochlor seaward of it (measured 22 m from
  // the sea at dp = 4 m, 31 m at dp = 2 m): the toe lies between the sea and 200 - L.
  const double L = 1e-4 * 0.025 * 20 * 20 / (2 * 4.15e-7 * 20);
  EXPECT_GT(last[toe], 200 - L);
  EXPECT_LT(last[toe], 200 - 4);
  // Steady: over the last two of six years the toe stays on its particle and the solute in
  // the aquifer within 0.1 %.
  const auto& earlier = *std::find_if(run.summary.begin(), run.summary.end(),
                                      [](const auto& r) { return r[0] >= 1.26e8; });
  EXPECT_EQ(earlier[toe], last[toe]);
  EXPECT_NEAR(earlier[solute] / last[solute], 1.0, 1e-3);
  // The solute balance: what came in through the sea face and did not leave is in the aquifer.
  EXPECT_NEAR(balance(run, "in") - balance(run, "out"), last[solute], 1e-6 * balance(run, "in"));
}

TEST(LeachatePlume, ThePlumeCarriesTheSeepagesSoluteDownstreamWithThePoreVelocity) {
  const auto options = geohazard::testing_support::verify_options("leachate-plume");
  const CaseRun run = run_case(options, options.scenes_dir + "/leachate-plume.prm", {"sph.dp=4"},
                               "leachate-plume-dp4");
  const auto& last = run.summary.back();
  const double t = last[0];
  // The seepage (3.1746e-9 m/s over the footprint's 50 m for 20 years) is in the aquifer, but
  // for the little that the dispersive tail carries out of the far face by then (measured
  // 7.6e-6 of it; the inflow box along the wall brought 8 times the seepage while the flow's
  // pairs with the box's walls took C in and the resident c out pair by pair).
  const double given = 3.1746e-9 * 50 * t;
  EXPECT_NEAR(last[column(run, "solute")], given, 1e-4 * given);
  EXPECT_LE(last[column(run, "solute")], given * (1 + 1e-12));
  EXPECT_NEAR(
      balance(run, "in") - balance(run, "out") + balance(run, "exchanged with impermeable walls"),
      last[column(run, "solute")], 1e-9 * given);
  EXPECT_LT(std::abs(balance(run, "exchanged with impermeable walls")), 1e-9 * given);
  // The plume's 1 % front moves downstream of the footprint's end (x = 100 m) with the pore
  // velocity v = K i / n = 3.33e-7 m/s, spread by sigma = sqrt(2 alpha_L v t): within three
  // sigma of 100 m + v t (measured 322 m against 310 m, sigma = 29 m).
  const double v = 1e-4 * 0.4 / 400 / 0.3, sigma = std::sqrt(2 * 2.0 * v * t);
  EXPECT_NEAR(last[column(run, "plume x max")], 100 + v * t, 3 * sigma);
  // Upstream only dispersion carries it against the flow: a few alpha_L behind the
  // footprint's start (x = 50 m), and never past the aquifer's bottom.
  EXPECT_GT(last[column(run, "plume x min")], 50 - 5 * 2.0 - 4);
  EXPECT_GE(last[column(run, "plume y min")], 0.0);
}

TEST(Elder, TwentyPercentHeavierBrineSinksInFingersStablyAndStaysWithinItsRange) {
  // The stiff case of a 20 % density contrast, on the Elder problem (Ra = 400) at
  // dp = 10 m for its 20 years.
  const auto options = geohazard::testing_support::verify_options("elder");
  const std::string scene = options.scenes_dir + "/elder.prm";
  // c over the run, in every yearly state.
  std::vector<double> years;
  for (int y = 1; y <= 20; ++y) years.push_back(y * 3.1536e7 * (1 - 1e-9));
  double c_low = 1e300, c_high = -1e300;
  const CaseRun run = run_case(options, scene, {"sph.dp=10"}, "elder-dp10", years,
                               [&](double, const geohazard::sph::ParticleSet& ps) {
                                 const double* c = ps.data(geohazard::sph::Field::concentration);
                                 for (std::size_t i = 0; i < ps.n_active(); ++i)
                                   if (ps.kind()[i] == geohazard::sph::Kind::fluid) {
                                     c_low = std::min(c_low, c[i]);
                                     c_high = std::max(c_high, c[i]);
                                   }
                               });
  // The same solute without its weight (rho_s = rho_0): no flow, diffusion alone.
  const CaseRun still = run_case(options, scene, {"sph.dp=10", "sph.transport.solute_density=1000"},
                                 "elder-dp10-still");
  const std::size_t y_min = column(run, "plume y min"), x_min = column(run, "plume x min"),
                    x_max = column(run, "plume x max"), solute = column(run, "solute");
  auto at_year = [](const CaseRun& r, double year) {
    return *std::find_if(r.summary.begin(), r.summary.end(),
                         [&](const auto& row) { return row[0] >= year * 3.1536e7 * 0.999; });
  };
  // Convection carries the brine far deeper than diffusion: measured, the 0.2 isochlor's
  // lowest particle 55 m above the base after 3 years (diffusion alone: 125 m), at the base's
  // row (5 m) by year 9.
  EXPECT_LT(at_year(run, 3)[y_min], at_year(still, 3)[y_min] - 40);
  EXPECT_LE(run.summary.back()[y_min], 15);
  // The problem is symmetric about x = 300 m, and so is the run.
  EXPECT_NEAR(run.summary.back()[x_min] + run.summary.back()[x_max], 600, 1e-9);
  // Measured c within [0, 0.959]; -0.012 while the water along the brine's box carried the
  // image's c instead of the box's ghost value.
  EXPECT_GE(c_low, -1e-3);
  EXPECT_LE(c_high, 1 + 1e-3);
  // The balance: in - out + the exchange with impermeable walls is the solute in the aquifer.
  // The exchange (measured 3e-7 of the inflow) was 1.4 % while a wall particle at the ends of
  // the brine's box took its kind from its own place instead of the pair's crossing.
  const double walls = balance(run, "exchanged with impermeable walls");
  EXPECT_NEAR(balance(run, "in") - balance(run, "out") + walls, run.summary.back()[solute],
              1e-9 * balance(run, "in"));
  EXPECT_LT(std::abs(walls), 2e-6 * balance(run, "in"));
}
