// The MSW dumpsite from its FEM state to its runout in one run (fem, coupling, sph): the waste
// carries the FEM mass, stays above the ground the foundation gives it, and with its strength
// halved runs out past both toes.
#include <gtest/gtest.h>

#include "tests/verification/verify_test_support.h"

#include <algorithm>
#include <cmath>

#include "coupling/coupling_stage.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"
#include "sph/sph_stage.h"

using namespace geohazard;
using namespace geohazard::pipelines;

TEST(CoupledDumpsite, TheWasteKeepsItsMassStaysOnTheGroundAndRunsOutPastBothToes) {
  const VerifyOptions options = geohazard::testing_support::verify_options("coupled-dumpsite");
  const SceneRun run = run_scene_case(options, "coupled-dumpsite.prm", {"sph.end_time=20"}, "run");
  ASSERT_EQ(run.status, 0);
  Scene& scene = *run.scene;
  const auto& seeded = scene.coupling_stage()->particles();
  // The waste's FEM mass: its area (9875 m2, meshes/sites/README.md) times 1223.2 kg/m3, to the
  // accuracy of the mesh's straight edges (the outline is polygonal: exact).
  double mass = 0;
  for (double m : seeded.mass) mass += m;
  EXPECT_NEAR(mass, 9875.0 * 1223.2, 1e-9 * mass);
  const auto& ps = scene.sph_stage()->particles();
  const double* x = ps.data(sph::Field::position);
  double west = 1e300, east = -1e300, lowest = 1e300;
  std::size_t n = 0;
  for (std::size_t i = 0; i < ps.n_active(); ++i) {
    if (ps.kind()[i] != sph::Kind::fluid) continue;
    ++n;
    west = std::min(west, x[2 * i]);
    east = std::max(east, x[2 * i]);
    // The foundation's surface under the waste and its flanks is z = 0 for x < 331 m and
    // falls to -1 m at 340 m and -1.67 m at 365 m (msw_dumpsite.csv): no particle goes below it
    // by more than half a spacing.
    const double ground = x[2 * i] < 331.1 ? 0.0 : -1.0 - 0.67 * std::clamp((x[2 * i] - 340) / 25, 0.0, 1.0);
    lowest = std::min(lowest, x[2 * i + 1] - ground);
  }
  EXPECT_EQ(n, seeded.size()) << "no particle may leave the domain";
  EXPECT_GT(lowest, -1.0) << "a particle sank through the ground";
  // Toes at x = 50 m (west) and 365 m (east); with phi' reduced to 14.9 deg both flanks
  // (26.6 and 21.8 deg) fail and run out by tens of metres (35 and 30 m after 40 s).
  EXPECT_LT(west, 50.0 - 10.0);
  EXPECT_GT(east, 365.0 + 10.0);
}
