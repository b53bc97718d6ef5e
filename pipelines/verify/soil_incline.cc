// A soil block on a 30 degree incline (a wall line) with Coulomb friction at its base: with a
// basal friction angle of 20 degrees it slides with g (sin 30 - cos 30 tan 20), with 35 degrees
// it stays. The acceleration is the slope of the block's mean velocity along the incline
// against time (least squares over the second half of the run, after the gravity-loading
// waves of the first instants).
#include "pipelines/verify/soil_incline.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/log.h"
#include "pipelines/scene.h"
#include "pipelines/verify/case_runner.h"

namespace geohazard::pipelines {

namespace {
constexpr double pi = 3.14159265358979323846;
constexpr double slope = 30 * pi / 180;
constexpr double target = 0.02;  ///< relative error of the sliding acceleration
}  // namespace

InclineRun run_soil_incline(const VerifyOptions& options, int level, double delta_deg) {
  const double dp = 0.02 / std::pow(2.0, level);
  const std::string name = "soil-incline-delta" + std::to_string(int(delta_deg)) + "-level" +
                           std::to_string(level);
  // Mean velocity of the block down the slope at 40 times of the run.
  const double end = 0.4;
  std::vector<double> times, speeds;
  for (int k = 1; k <= 40; ++k) times.push_back(end * k / 40);
  const double down[2] = {-std::cos(slope), -std::sin(slope)};
  auto observer = [&](double, const sph::ParticleSet& ps) {
    const double* v = ps.data(sph::Field::velocity);
    const double* m = ps.data(sph::Field::mass);
    double mv = 0, mass = 0;
    for (std::size_t i = 0; i < ps.n_active(); ++i) {
      if (ps.kind()[i] != sph::Kind::fluid) continue;
      mv += m[i] * (v[2 * i] * down[0] + v[2 * i + 1] * down[1]);
      mass += m[i];
    }
    speeds.push_back(mv / mass);
  };
  const CaseRun run =
      run_case(options, options.scenes_dir + "/soil-incline.prm",
               {setting("sph.dp", dp), setting("sph.soil.wall_friction_angle", delta_deg), "sph.end_time=0.4"}, name, times, observer);
  const double g = run.scene->parameters().real("sph.gravity");
  InclineRun out;
  out.delta_deg = delta_deg;
  out.expected = std::max(0.0, g * (std::sin(slope) - std::cos(slope) * std::tan(delta_deg * pi / 180)));
  // Least-squares slope of v(t) over the second half.
  double st = 0, sv = 0, stt = 0, stv = 0, n = 0;
  for (std::size_t k = 0; k < speeds.size(); ++k) {
    if (times[k] < 0.5 * end) continue;
    st += times[k];
    sv += speeds[k];
    stt += times[k] * times[k];
    stv += times[k] * speeds[k];
    n += 1;
  }
  out.acceleration = (n * stv - st * sv) / (n * stt - st * st);
  out.final_speed = speeds.empty() ? 0 : speeds.back();
  out.result = level_result(run, level, dp);
  if (out.expected > 0) {
    out.result.error = std::abs(out.acceleration - out.expected) / out.expected;
    out.result.passed = out.result.error <= target;
  } else {
    // Holding: the block may creep by no more than 2 % of the speed a 20 degree base would
    // give it by the end.
    const double reference = g * (std::sin(slope) - std::cos(slope) * std::tan(20 * pi / 180)) * end;
    out.result.error = std::abs(out.final_speed) / reference;
    out.result.passed = out.result.error <= target;
  }
  return out;
}

int verify_soil_incline(const VerifyOptions& options) {
  bool passed = true;
  // One table per basal friction angle (sliding and holding), so that each plots as a series.
  for (const double delta : {20.0, 35.0}) {
    std::vector<std::vector<double>> rows;
    bool finest = false;
    for (int k = 0; k < options.levels; ++k) {
      const InclineRun r = run_soil_incline(options, k, delta);
      finest = r.result.passed;
      rows.push_back({delta, double(k), r.result.dp, double(r.result.particles),
                      double(r.result.steps), r.result.wall_seconds, r.acceleration, r.expected,
                      r.final_speed, r.result.error, r.result.passed ? 1.0 : 0.0});
      std::ostringstream m;
      m << "  soil-incline delta = " << delta << " deg level " << k << ": dp = " << r.result.dp
        << " m, " << r.result.particles << " particles, " << r.result.steps << " steps, "
        << r.result.wall_seconds << " s, acceleration " << r.acceleration << " m/s2 (expected "
        << r.expected << "), final speed " << r.final_speed << " m/s, error "
        << 100 * r.result.error << " %";
      core::Log::info(m.str());
    }
    passed = passed && finest;
    const bool slides = delta < 30;
    write_table(options.output_dir + "/soil-incline-" + (slides ? "slide" : "hold") + ".csv",
                {"delta [deg]", "level", "dp [m]", "particles", "steps", "wall [s]",
                 "acceleration [m/s2]", "expected [m/s2]", "final speed [m/s]",
                 slides ? "error (acceleration)" : "error (final speed / 20-degree block's)",
                 "passed"},
                rows);
  }
  return passed ? 0 : 1;
}

}  // namespace geohazard::pipelines
