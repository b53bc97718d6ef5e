// The flow of the transport module in its stiff range (issue 21: k_f = 1e-9 m/s with a large
// storage contrast keeps a usable dt): a head step at one face of the Ogata-Banks strip,
// h = H erfc(x / (2 sqrt(K t / S_s))) while the far face is not reached, at two specific
// storages 1e4 apart. The implicit flow keeps the transport's own step at both: at the smaller
// storage that step is thousands of times the flow's explicit limit dp^2 S_s / (4 K), and the
// head stays within [0, H] and comes to its steady line.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <string>
#include <vector>

#include "pipelines/scene.h"
#include "sph/sph_stage.h"

using namespace geohazard;

namespace {

struct HeadRun {
  sph::StageResult result;
  std::vector<double> x, h;  ///< the medium's particles: position along the strip, head
};

HeadRun run_head_step(double Ss, double end, double cfl) {
  const std::string scene_file =
      std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes/ogata-banks.prm";
  // The left face's head steps from 0 to 1 m at t = 1 s; the right face stays at 0.
  pipelines::Scene scene(scene_file,
                         {"sph.transport.flow=darcy", "sph.transport.darcy_flux=0, 0",
                          "sph.transport.hydraulic_conductivity=1e-9",
                          "sph.transport.specific_storage=" + std::to_string(Ss),
                          "sph.transport.heads=-1, -1, 0.00001, 1: head 0 @ 0, 0 @ 1, 1 @ 1; "
                          "0.29999, -1, 1, 1: head 0",
                          "sph.end_time=" + std::to_string(end), "sph.cfl=" + std::to_string(cfl),
                          "output.visual_interval=0"});
  sph::SphStage& stage = *scene.sph_stage();
  stage.set_progress(false);
  const std::string dir = testing::TempDir() + "/transport-flow-stiff/" + std::to_string(Ss);
  std::filesystem::remove_all(dir);
  HeadRun out;
  out.result = stage.run(dir);
  const auto& ps = stage.particles();
  const double* x = ps.data(sph::Field::position);
  const double* h = ps.data(sph::Field::head);
  for (std::size_t i = 0; i < ps.n_active(); ++i)
    if (ps.kind()[i] == sph::Kind::fluid) {
      out.x.push_back(x[2 * i]);
      out.h.push_back(h[i]);
    }
  return out;
}

TEST(TransportStiff, AFlowOfOneNanometrePerSecondKeepsTheTransportsTimeStep) {
  const double K = 1e-9, dp = 0.005, L = 0.3;
  // S_s = 1e-2 1/m: K / S_s = 1e-7 m2/s; at t = 2e4 s the step has spread over 2 sqrt(D t) =
  // 9 cm of the 30 cm strip. A tenth of the transport's step resolves it in time.
  const double Ss = 1e-2, t = 2e4;
  const HeadRun slow = run_head_step(Ss, t + 1, 0.05);
  double largest = 0;
  for (std::size_t k = 0; k < slow.x.size(); ++k) {
    const double exact = std::erfc(slow.x[k] / (2 * std::sqrt(K / Ss * t)));
    largest = std::max(largest, std::abs(slow.h[k] - exact));
  }
  // Measured: 7.0e-4 of the step H.
  EXPECT_LT(largest, 3e-3);

  // S_s = 1e-6 1/m, K / S_s = 1e-3 m2/s: the strip's head settles within about L^2 / (pi^2 D) =
  // 9 s. The run takes the transport's step, the same as with S_s = 1e-2.
  const HeadRun fast = run_head_step(1e-6, 2000, 0.5);
  const HeadRun fast_slow_storage = run_head_step(Ss, 2000, 0.5);
  EXPECT_EQ(fast.result.steps, fast_slow_storage.result.steps);
  const double explicit_limit = dp * dp * 1e-6 / (4 * K);
  EXPECT_GT(fast.result.min_dt, 1000 * explicit_limit)
      << "dt " << fast.result.min_dt << " s against the explicit flow limit " << explicit_limit;
  double line = 0, low = 1e300, high = -1e300;
  for (std::size_t k = 0; k < fast.x.size(); ++k) {
    line = std::max(line, std::abs(fast.h[k] - (1 - fast.x[k] / L)));
    low = std::min(low, fast.h[k]);
    high = std::max(high, fast.h[k]);
  }
  EXPECT_LT(line, 1e-10);  // the steady line between the faces' heads (measured 2e-14)
  EXPECT_GE(low, 0.0);
  EXPECT_LE(high, 1.0);
}

}  // namespace
