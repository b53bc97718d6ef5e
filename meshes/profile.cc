#include "meshes/profile.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "core/error.h"

namespace geohazard::meshes {

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n");
  return s.substr(b, e - b + 1);
}

std::vector<std::string> split(const std::string& s, char sep) {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(s);
  while (std::getline(in, field, sep)) out.push_back(trim(field));
  if (!s.empty() && s.back() == sep) out.emplace_back();
  return out;
}

std::string number(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// Errors of one file: "FILE: line N: message".
struct Reporter {
  std::string file;
  [[noreturn]] void fail(int line, const std::string& message) const {
    throw core::InputError(file, "", "line " + std::to_string(line) + ": " + message);
  }
  double to_number(int line, const std::string& text, const std::string& what) const {
    char* end = nullptr;
    const double v = std::strtod(text.c_str(), &end);
    if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
      fail(line, "'" + text + "' is not a number (" + what + ")");
    return v;
  }
};

bool valid_name(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-';
  });
}

const char* known_keys = "name, mesh_size, base, left, right, below.POLYLINE";

}  // namespace

double ProfilePolyline::z(double x) const {
  if (x <= points.front()[0]) return points.front()[1];
  if (x >= points.back()[0]) return points.back()[1];
  const auto it =
      std::upper_bound(points.begin(), points.end(), x,
                       [](double v, const std::array<double, 2>& p) { return v < p[0]; });
  const auto& b = *it;
  const auto& a = *(it - 1);
  if (x == a[0]) return a[1];
  return a[1] + (b[1] - a[1]) * (x - a[0]) / (b[0] - a[0]);
}

int ProfilePolyline::line_at(double x) const {
  std::size_t i = 0;
  while (i + 1 < points.size() && points[i + 1][0] <= x) ++i;
  return lines[i];
}

std::vector<std::string> Profile::materials() const {
  std::vector<std::string> out;
  auto add = [&](const std::string& polyline) {
    const std::string& m = material_below.at(polyline);
    if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  };
  add(surface.name);
  for (const auto& i : interfaces) add(i.name);
  return out;
}

Profile read_profile(const std::string& file) {
  const Reporter r{file};
  if (!std::filesystem::is_regular_file(file))
    throw core::InputError(file, "", "profile file not found");
  std::ifstream in(file);
  if (!in) throw core::InputError(file, "", "cannot open the profile file");

  Profile p;
  p.file = file;
  p.name = std::filesystem::path(file).stem().string();
  std::map<std::string, int> key_line;           // header key -> its line
  std::map<std::string, std::string> below_key;  // polyline -> material from below.* keys
  std::map<std::string, ProfilePolyline> polylines;
  std::vector<std::string> order;  // polyline names in order of appearance
  bool columns_seen = false, any_content = false;
  std::optional<double> left, right;

  std::string raw;
  int n = 0;
  while (std::getline(in, raw)) {
    ++n;
    const std::string line = trim(raw);
    if (line.empty()) continue;
    any_content = true;
    if (line[0] == '#') {
      const auto eq = line.find('=');
      if (eq == std::string::npos) continue;  // a comment
      const std::string key = trim(line.substr(1, eq - 1));
      const std::string value = trim(line.substr(eq + 1));
      if (!key_line.emplace(key, n).second)
        r.fail(n, "header key '" + key + "' is given twice (first on line " +
                      std::to_string(key_line[key]) + ")");
      if (key == "name") {
        if (!valid_name(value))
          r.fail(n, "name '" + value + "' must be letters, digits, '_' or '-'");
        p.name = value;
      } else if (key == "mesh_size") {
        p.mesh_size = r.to_number(n, value, "mesh_size");
        if (p.mesh_size <= 0) r.fail(n, "mesh_size = " + value + " must be larger than 0");
      } else if (key == "base") {
        p.base = r.to_number(n, value, "base");
      } else if (key == "left") {
        left = r.to_number(n, value, "left");
      } else if (key == "right") {
        right = r.to_number(n, value, "right");
      } else if (key.rfind("below.", 0) == 0 && key.size() > 6) {
        if (!valid_name(value))
          r.fail(n, "material name '" + value + "' must be letters, digits, '_' or '-'");
        below_key[key.substr(6)] = value;
      } else {
        r.fail(n, "unknown header key '" + key + "'; the keys are " + known_keys);
      }
      continue;
    }
    const auto fields = split(line, ',');
    if (!columns_seen) {
      if (fields != std::vector<std::string>{"polyline", "x", "z"})
        r.fail(n,
               "expected the column line 'polyline,x,z' before the points, found '" + line + "'");
      columns_seen = true;
      continue;
    }
    if (fields.size() < 3)
      r.fail(n, "missing columns: " + std::to_string(fields.size()) +
                    " found, expected 3 (polyline,x,z)");
    if (fields.size() > 3)
      r.fail(n, std::to_string(fields.size()) + " columns found, expected 3 (polyline,x,z)");
    const std::string& name = fields[0];
    if (!valid_name(name))
      r.fail(n, "polyline name '" + name + "' must be letters, digits, '_' or '-'");
    const double x = r.to_number(n, fields[1], "column x");
    const double z = r.to_number(n, fields[2], "column z");
    auto [it, added] = polylines.try_emplace(name);
    ProfilePolyline& poly = it->second;
    if (added) {
      poly.name = name;
      order.push_back(name);
    }
    if (!poly.points.empty() && x <= poly.points.back()[0])
      r.fail(n, "x = " + fields[1] + " of polyline '" + name +
                    "' is not larger than x = " + number(poly.points.back()[0]) + " on line " +
                    std::to_string(poly.lines.back()) +
                    ": the points of a polyline go left to right, x increasing");
    poly.points.push_back({x, z});
    poly.lines.push_back(n);
  }
  p.n_lines = n;
  if (!any_content) r.fail(1, "the profile file is empty");
  if (!columns_seen) r.fail(n, "no column line 'polyline,x,z' and no points");
  if (!polylines.count("surface"))
    r.fail(n, "no 'surface' polyline: the ground surface is required (end of file)");
  for (const auto& name : order) {
    const auto& poly = polylines.at(name);
    if (poly.points.size() < 2)
      r.fail(poly.lines.front(),
             "polyline '" + name + "' has 1 point; a polyline needs at least 2");
  }
  if (!key_line.count("base"))
    r.fail(n, "no '# base = Z' header key: the base elevation is required");

  // Materials: every polyline but the water table names the material below it.
  for (const auto& [polyline, material] : below_key) {
    const int line = key_line.at("below." + polyline);
    if (polyline == "water_table")
      r.fail(line, "the water table is not a layer boundary and takes no material");
    if (!polylines.count(polyline))
      r.fail(line, "below." + polyline + ": there is no polyline '" + polyline + "'");
  }
  p.surface = polylines.at("surface");
  for (const auto& name : order) {
    const auto& poly = polylines.at(name);
    if (name == "water_table") {
      p.water_table = poly;
      continue;
    }
    const auto m = below_key.find(name);
    if (m == below_key.end())
      r.fail(poly.lines.front(),
             (name == "surface" ? "the ground surface" : "interface '" + name + "'") +
                 std::string(" names no material: add '# below.") + name + " = MATERIAL'");
    p.material_below[name] = m->second;
    if (name != "surface") p.interfaces.push_back(poly);
  }

  // Extents.
  p.left = left.value_or(p.surface.points.front()[0]);
  p.right = right.value_or(p.surface.points.back()[0]);
  if (p.right <= p.left)
    r.fail(key_line.count("right")  ? key_line.at("right")
           : key_line.count("left") ? key_line.at("left")
                                    : n,
           "right extent " + number(p.right) + " is not larger than left extent " + number(p.left));

  // Geometry: evaluate every layer polyline at all their vertices inside the extent.
  std::set<double> xs{p.left, p.right};
  for (const auto* poly : [&] {
         std::vector<const ProfilePolyline*> v{&p.surface};
         for (const auto& i : p.interfaces) v.push_back(&i);
         return v;
       }())
    for (const auto& pt : poly->points)
      if (pt[0] > p.left && pt[0] < p.right) xs.insert(pt[0]);
  double z_range = std::abs(p.base);
  for (const auto& [name, poly] : polylines)
    for (const auto& pt : poly.points) z_range = std::max(z_range, std::abs(pt[1]));
  const double tol = 1e-9 * std::max(p.right - p.left, z_range);

  for (double x : xs)
    if (p.surface.z(x) <= p.base + tol)
      r.fail(p.surface.line_at(x), "the ground surface at x = " + number(x) +
                                       " (z = " + number(p.surface.z(x)) +
                                       ") is not above the base z = " + number(p.base));
  for (const auto& i : p.interfaces)
    for (double x : xs) {
      if (i.z(x) > p.surface.z(x) + tol)
        r.fail(i.line_at(x), "interface '" + i.name + "' crosses the ground surface: z = " +
                                 number(i.z(x)) + " at x = " + number(x) + " lies above the " +
                                 "surface's z = " + number(p.surface.z(x)) + " (line " +
                                 std::to_string(p.surface.line_at(x)) + ")");
      if (i.z(x) < p.base - tol)
        r.fail(i.line_at(x), "interface '" + i.name + "' at x = " + number(x) + " (z = " +
                                 number(i.z(x)) + ") lies below the base z = " + number(p.base));
    }
  for (std::size_t a = 0; a < p.interfaces.size(); ++a)
    for (std::size_t b = a + 1; b < p.interfaces.size(); ++b) {
      const auto& A = p.interfaces[a];
      const auto& B = p.interfaces[b];
      int sign = 0;
      double x_prev = p.left;
      for (double x : xs) {
        const double d = A.z(x) - B.z(x);
        const int s = d > tol ? 1 : d < -tol ? -1 : 0;
        if (s != 0 && sign != 0 && s != sign)
          r.fail(B.line_at(x_prev),
                 "interface '" + B.name + "' crosses interface '" + A.name + "' (line " +
                     std::to_string(A.line_at(x_prev)) + ") between x = " + number(x_prev) +
                     " and x = " + number(x) + "; interfaces may touch but not cross");
        if (s != 0) sign = s;
        x_prev = x;
      }
    }
  // Top down: an interface lies above another wherever they differ.
  std::stable_sort(p.interfaces.begin(), p.interfaces.end(),
                   [&](const ProfilePolyline& a, const ProfilePolyline& b) {
                     double sa = 0, sb = 0;
                     for (double x : xs) sa += a.z(x), sb += b.z(x);
                     return sa > sb;
                   });
  return p;
}

}  // namespace geohazard::meshes
