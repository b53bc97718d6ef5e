#pragma once
/// Probes and gauges declared in the scene, sampled by the solver during the run and written as
/// CSV time series: points and lines (Shepard-normalised SPH interpolation of the fluid fields),
/// control volumes (fluid mass, kinetic energy, particle count, mean velocity in a box), surface
/// level gauges (elevation of the free surface above a horizontal position), and the pressure
/// force of the fluid on each walled tank face.

#include <string>
#include <vector>

#include "core/time_series.h"
#include "sph/cell_grid.h"
#include "sph/geometry.h"
#include "sph/module.h"
#include "sph/particles.h"

namespace geohazard::core {
class ParameterSchema;
class Parameters;
}  // namespace geohazard::core

namespace geohazard::sph {

class Probes {
 public:
  static void declare_parameters(core::ParameterSchema& schema);
  /// Reads and checks the probe keys against the scene's fields; throws InputError.
  Probes(const core::Parameters& prm, const Environment& env, const TankGeometry& geometry,
         const ParticleSet& particles);

  bool empty() const;
  /// Simulated time between samples [s].
  double interval() const { return interval_; }
  /// Opens the CSV series in directory.
  void open(const std::string& directory);
  /// Reloads rows up to time from existing files (restart).
  void resume(double time);
  void sample(double time, const ParticleSet& particles, const CellGrid& grid);
  void flush() const;

  /// Free-surface elevation [m] above the horizontal position xh (x in 2D, x,y in 3D): the top of
  /// the highest fluid particle whose horizontal distance to xh is at most dp/2, plus dp/2 (the
  /// convention of the front position); NaN where the column holds no fluid.
  double surface_level(const double* xh, const ParticleSet& particles) const;

  /// Interpolated field values at point x: for each probe field, its components.
  std::vector<double> interpolate(const double* x, const ParticleSet& particles,
                                  const CellGrid& grid) const;

 private:
  /// Throws InputError when the probe series could not fit in the machine's memory.
  void check_memory(const core::Parameters& prm) const;

  Environment env_;
  std::vector<Field> fields_;
  std::vector<std::array<double, 3>> points_;
  struct Line {
    std::array<double, 3> a, b;
    int n;
  };
  std::vector<Line> lines_;
  std::vector<Box> volumes_;
  std::vector<std::array<double, 2>> gauges_;  ///< horizontal positions of the level gauges [m]
  std::vector<int> wall_faces_;
  TankGeometry geometry_;
  double interval_;
  core::TimeSeries point_series_, volume_series_, gauge_series_, wall_series_;
  std::vector<core::TimeSeries> line_series_;
};

}  // namespace geohazard::sph
