#include "sph/wall_boxes.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "core/error.h"
#include "core/parameters.h"
#include "sph/particles.h"
#include "sph/wall_image.h"

namespace geohazard::sph {

namespace {

/// Reads text as one finite or infinite number with nothing but blanks around it.
bool parse_number(const std::string& text, double& v) {
  std::size_t used = 0;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    return false;
  }
  return text.find_first_not_of(" \t", used) == std::string::npos;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

double WallBox::at(double t) const {
  if (series.empty()) return value;
  // The first point later than t: before it the series is linear, a step takes the later value.
  const auto later =
      std::upper_bound(series.begin(), series.end(), t,
                       [](double s, const std::array<double, 2>& p) { return s < p[0]; });
  if (later == series.begin()) return series.front()[1];
  if (later == series.end()) return series.back()[1];
  const auto& a = *(later - 1);
  const auto& b = *later;
  return a[1] + (b[1] - a[1]) * (t - a[0]) / (b[0] - a[0]);
}

std::vector<WallBox> read_wall_boxes(const core::Parameters& prm, const std::string& key, int dim,
                                     const std::vector<std::string>& words,
                                     const std::string& symbol, const std::string& meaning) {
  // "': head H'", or "': fixed C' or ': open C'".
  std::string forms;
  for (const auto& w : words)
    forms += (forms.empty() ? "'" : " or '") + (": " + w + " " + symbol + "'");
  const std::string corners = dim == 2 ? "x0, y0, x1, y1" : "x0, y0, z0, x1, y1, z1";
  std::vector<WallBox> boxes;
  std::stringstream entries(prm.text(key));
  std::string entry;
  while (std::getline(entries, entry, ';')) {
    if (entry.find_first_not_of(" \t") == std::string::npos) continue;
    const std::size_t colon = entry.find(':');
    auto fail = [&](const std::string& why) {
      throw core::InputError(prm.source_file(), key, "entry '" + entry + "': " + why);
    };
    if (colon == std::string::npos)
      fail("expected '" + corners + ": " + words.front() + " " + symbol + "'");
    std::vector<double> box;
    std::stringstream coords(entry.substr(0, colon));
    std::string c;
    while (std::getline(coords, c, ',')) {
      double v = 0;
      if (!parse_number(c, v)) fail("'" + c + "' is not a number");
      box.push_back(v);
    }
    if (static_cast<int>(box.size()) != 2 * dim)
      fail("a box needs " + std::to_string(2 * dim) + " coordinates in " + std::to_string(dim) +
           "D (" + corners + ")");
    std::stringstream rest(entry.substr(colon + 1));
    std::string word;
    const std::string expected = "expected " + forms + " with " + symbol + " " + meaning +
                                 " (or a time series '" + symbol + "0 @ t0, " + symbol +
                                 "1 @ t1, ...' [s])";
    if (!(rest >> word) || std::find(words.begin(), words.end(), word) == words.end())
      fail(expected);
    std::string tail;
    std::getline(rest, tail);
    std::vector<std::array<double, 2>> points;
    if (tail.find('@') == std::string::npos) {
      points.push_back({0, 0});
      if (!parse_number(tail, points.back()[1])) fail(expected);
    } else {
      std::stringstream items(tail);
      std::string item;
      while (std::getline(items, item, ',')) {
        const std::size_t at = item.find('@');
        double v = 0, t = 0;
        if (at == std::string::npos || !parse_number(item.substr(0, at), v) ||
            !parse_number(item.substr(at + 1), t))
          fail("series point '" + item + "': expected '" + symbol + " @ t' [s]");
        if (!points.empty() && t < points.back()[0])
          fail("the series' times must not decrease (" + number(t) + " s after " +
               number(points.back()[0]) + " s)");
        if (points.size() >= 2 && t == points.back()[0] && t == points[points.size() - 2][0])
          fail("three series points at " + number(t) + " s (a step takes two)");
        points.push_back({t, v});
      }
    }
    for (const auto& p : points)
      if (!std::isfinite(p[1]) || !std::isfinite(p[0])) fail("the value must be finite");
    WallBox w;
    for (int d = 0; d < dim; ++d) {
      w.lo[d] = std::min(box[d], box[dim + d]);
      w.hi[d] = std::max(box[d], box[dim + d]);
    }
    w.word = word;
    if (points.size() > 1 || tail.find('@') != std::string::npos) w.series = points;
    w.value = points.front()[1];
    boxes.push_back(w);
  }
  return boxes;
}

int wall_box_of(const std::vector<WallBox>& boxes, const ParticleSet& ps, std::size_t i) {
  if (ps.kind()[i] != Kind::wall || !ps.has(Field::wall_image)) return -1;
  double b[3] = {};
  wall_surface_point(ps.data(Field::position), ps.data(Field::wall_image), i, ps.dim(), b);
  for (std::size_t k = 0; k < boxes.size(); ++k)
    if (boxes[k].holds(b, ps.dim())) return static_cast<int>(k);
  return -1;
}

void check_wall_boxes_hold_walls(const std::vector<WallBox>& boxes, const ParticleSet& ps,
                                 const std::string& file, const std::string& key,
                                 const std::string& effect) {
  const int D = ps.dim();
  const double* x = ps.data(Field::position);
  const double* image = ps.has(Field::wall_image) ? ps.data(Field::wall_image) : nullptr;
  for (std::size_t k = 0; k < boxes.size(); ++k) {
    const WallBox& w = boxes[k];
    std::size_t held = 0;
    for (std::size_t i = 0; image && i < ps.size(); ++i) {
      if (ps.kind()[i] != Kind::wall) continue;
      double b[3] = {};
      wall_surface_point(x, image, i, D, b);
      held += w.holds(b, D) ? 1 : 0;
    }
    if (held == 0) {
      std::ostringstream m;
      m << "box " << k + 1 << " (";
      for (int d = 0; d < D; ++d) m << (d ? ", " : "") << w.lo[d];
      for (int d = 0; d < D; ++d) m << ", " << w.hi[d];
      m << ": " << w.word << " " << w.value << ") holds the wall surface of no wall particle: it "
        << effect << " (the wall surface lies midway between a wall particle and its mirror image)";
      throw core::InputError(file, key, m.str());
    }
  }
}

}  // namespace geohazard::sph
