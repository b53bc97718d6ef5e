#pragma once
/// Boxes of wall particles that a module holds at a value (the soil's drained walls at a head,
/// the solute's boundaries at a concentration): the scene key's ';'-separated entries
/// `x0, y0, x1, y1: WORD VALUE` (2D; 3D adds z0 and z1). A wall particle belongs to a box when
/// its wall surface point (midway between the particle and its mirror image) lies inside.
/// VALUE may be a time series `v0 @ t0, v1 @ t1, ...` [value @ s]:
/// linear between its points, v0 before t0 and the last value after the last time; two points
/// at the same time make a step (the later value holds from that time on).

#include <array>
#include <string>
#include <vector>

namespace geohazard::core {
class Parameters;
}

namespace geohazard::sph {

class ParticleSet;

struct WallBox {
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  std::string word;  ///< the entry's word (one of the key's kinds)
  double value = 0;  ///< the value now: the series' at the last set_time
  std::vector<std::array<double, 2>> series;  ///< (t [s], value) points; empty: constant
  /// The series' value at time t [s] (value when constant).
  double at(double t) const;
  /// Sets value to the series' value at time t [s].
  void set_time(double t) {
    if (!series.empty()) value = at(t);
  }
  /// Whether the box holds point b (dim coordinates).
  bool holds(const double* b, int dim) const {
    for (int d = 0; d < dim; ++d)
      if (b[d] < lo[d] || b[d] > hi[d]) return false;
    return true;
  }
};

/// Reads the boxes of key; each entry's word must be one of words, followed by a finite number
/// (symbol and meaning name it in the messages: "H", "the total head [m]") or a time series.
/// Throws InputError naming the key and the entry.
std::vector<WallBox> read_wall_boxes(const core::Parameters& prm, const std::string& key, int dim,
                                     const std::vector<std::string>& words,
                                     const std::string& symbol, const std::string& meaning);

/// Throws InputError naming the key when a box holds the wall surface of no wall particle of
/// particles (with Field::wall_image); effect says what such a box would fail to do.
void check_wall_boxes_hold_walls(const std::vector<WallBox>& boxes, const ParticleSet& particles,
                                 const std::string& file, const std::string& key,
                                 const std::string& effect);

/// The index of the first box that holds wall particle i's surface point, -1 if none.
int wall_box_of(const std::vector<WallBox>& boxes, const ParticleSet& particles, std::size_t i);

}  // namespace geohazard::sph
