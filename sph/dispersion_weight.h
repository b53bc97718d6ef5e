#pragma once
/// The pair weight of a hydrodynamic dispersion tensor of any orientation in the solute's
/// Laplacian (sph/transport.cc), in 2D.
///
/// Dispersion is transversely isotropic about the pore velocity v:
///   D_h = D_T (I + (a - 1) v^ v^T),  D_T = alpha_T |v| + D*,  a = (alpha_L |v| + D*) / D_T >= 1.
/// Brookshaw's sum with a pair weight M(e) in place of 2 D (e = x_ij / r),
///   div(D_h grad c)_i = sum_j V_j M(e_ij) (c_j - c_i) |F_ij| r^2 / (r^2 + eta^2) / lambda,
/// gives D_h : grad grad c for a quadratic c when the sum's second moment of M is that of 2 D_h
/// (lambda: the isotropic weight's). Espanol & Revenga's M = (d + 2) e.D.e - tr D has that
/// moment in the continuum, but it is negative across v^ once a exceeds 3 in 2D, and the
/// usual dispersivities (alpha_L / alpha_T = 10) exceed it: a negative weight lets c leave
/// [0, 1]. The weight of the affine map that takes D_h to D_T I,
///   m(a, c^2) = a^(-1/2) ((1 - c^2) + c^2 / a)^(-2),  c = e . v^
/// (sph/anisotropic_darcy.h), is positive for every a. Its lattice sum misses the second moment
/// by up to 64 % at a = 10 and depends on how v^ lies on the lattice, so the weight carries a
/// quadratic factor fitted on the lattice,
///   M(e) = 2 D_T m(a, (e . v^)^2) e.Q.e,
/// with the symmetric Q(a, theta) (theta the angle of v^ from the x axis) that makes the lattice
/// second moment exactly 2 D_h: three equations (xx, yy, xy) for three unknowns. The sum is then
/// consistent (second order) on the lattice for every orientation and ratio in the table, and
/// the weight stays positive where Q is positive definite (checked by the calibration and
/// reported by smallest_eigenvalue()). A table over ln a and theta (bilinear) serves the pairs.
/// (The layered conductivity of sph/anisotropic_darcy.h is the case theta = 90 degrees; it
/// keeps its own one-dimensional table, which the Charny and Terzaghi figures were measured
/// with.)
#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "sph/anisotropic_darcy.h"

namespace geohazard::sph {

class DispersionWeight {
 public:
  /// The largest D_L / D_T the table covers.
  static constexpr double largest_ratio = 100;

  /// Fits Q on the lattice of spacing dp for the Laplacian's radial weight
  /// |F(r)| r^2 / (r^2 + eta2) of kernel (2D).
  template <class K>
  void calibrate(const K& kernel, double dp, double eta2) {
    static_assert(K::dimension == 2, "the dispersion weight is two-dimensional");
    const int reach = static_cast<int>(std::ceil(kernel.support() / dp)) + 1;
    struct Neighbour {
      double w, ex, ey, x, y;
    };
    std::vector<Neighbour> lattice;
    double iso = 0;
    for (int i = -reach; i <= reach; ++i)
      for (int j = -reach; j <= reach; ++j) {
        if (i == 0 && j == 0) continue;
        const double r2 = (i * i + j * j) * dp * dp, r = std::sqrt(r2);
        if (r >= kernel.support()) continue;
        const double w = -dp * dp * kernel.gradient_factor(r) * r2 / (r2 + eta2);
        lattice.push_back({w, i * dp / r, j * dp / r, i * dp, j * dp});
        iso += w * i * i * dp * dp;
      }
    table_.assign(n_ratio * n_angle, {1, 1, 0});
    smallest_eigenvalue_ = 1e300;
    for (int p = 0; p < n_ratio; ++p)
      for (int t = 0; t < n_angle; ++t) {
        const double a = ratio(p), theta = angle(t);
        const double vx = std::cos(theta), vy = std::sin(theta);
        // Rows: the xx, yy, xy second moments; columns: the parts of e.Q.e (Qxx ex^2,
        // Qyy ey^2, Qxy 2 ex ey).
        double A[3][3] = {}, b[3];
        for (const auto& q : lattice) {
          const double c = q.ex * vx + q.ey * vy;
          const double m = q.w * AnisotropicWeight::continuum(a, c * c, 2);
          const double part[3] = {q.ex * q.ex, q.ey * q.ey, 2 * q.ex * q.ey};
          const double moment[3] = {q.x * q.x, q.y * q.y, q.x * q.y};
          for (int r = 0; r < 3; ++r)
            for (int k = 0; k < 3; ++k) A[r][k] += m * part[k] * moment[r];
        }
        b[0] = iso * (1 + (a - 1) * vx * vx);
        b[1] = iso * (1 + (a - 1) * vy * vy);
        b[2] = iso * (a - 1) * vx * vy;
        const std::array<double, 3> q = solve(A, b);
        table_[p * n_angle + t] = q;
        const double mean = 0.5 * (q[0] + q[1]), half = 0.5 * (q[0] - q[1]);
        smallest_eigenvalue_ =
            std::min(smallest_eigenvalue_, mean - std::sqrt(half * half + q[2] * q[2]));
      }
  }

  /// M(e) / (2 D_T) for D_L / D_T = a in [1, largest_ratio] (clamped), the unit pore velocity
  /// direction (vx, vy) and the pair direction (ex, ey).
  double operator()(double a, double vx, double vy, double ex, double ey) const {
    a = std::min(largest_ratio, std::max(1.0, a));
    const double c = ex * vx + ey * vy;
    // The angle of +-v^ in [0, pi).
    double theta = std::atan2(vy, vx);
    if (theta < 0) theta += M_PI;
    if (theta >= M_PI) theta -= M_PI;
    const double u = std::log(a) / ratio_step;
    const int p = std::min(n_ratio - 2, static_cast<int>(u));
    const double fp = std::min(1.0, u - p);
    const double s = theta / angle_step;
    const int t = std::min(n_angle - 1, static_cast<int>(s));
    const double ft = s - t;
    const int t1 = (t + 1) % n_angle;  // periodic in theta
    double q[3];
    for (int k = 0; k < 3; ++k) {
      const double lo = table_[p * n_angle + t][k] * (1 - ft) + table_[p * n_angle + t1][k] * ft;
      const double hi =
          table_[(p + 1) * n_angle + t][k] * (1 - ft) + table_[(p + 1) * n_angle + t1][k] * ft;
      q[k] = lo * (1 - fp) + hi * fp;
    }
    return AnisotropicWeight::continuum(a, c * c, 2) *
           (q[0] * ex * ex + q[1] * ey * ey + 2 * q[2] * ex * ey);
  }

  /// The smallest eigenvalue of Q over the table: the weight is positive when it is.
  double smallest_eigenvalue() const { return smallest_eigenvalue_; }

 private:
  static constexpr int n_ratio = 121;  ///< over ln a in [0, ln 100]
  static constexpr int n_angle = 360;  ///< over theta in [0, pi), half a degree apart
  static constexpr double ratio_step = 4.605170185988091 / (n_ratio - 1);
  static constexpr double angle_step = M_PI / n_angle;
  static double ratio(int p) { return std::exp(p * ratio_step); }
  static double angle(int t) { return t * angle_step; }
  static std::array<double, 3> solve(double A[3][3], const double b[3]) {
    // Cramer's rule: the system is 3 x 3 and well conditioned (Q = I at a = 1).
    auto det = [](double M[3][3]) {
      return M[0][0] * (M[1][1] * M[2][2] - M[1][2] * M[2][1]) -
             M[0][1] * (M[1][0] * M[2][2] - M[1][2] * M[2][0]) +
             M[0][2] * (M[1][0] * M[2][1] - M[1][1] * M[2][0]);
    };
    const double d = det(A);
    std::array<double, 3> x{};
    for (int k = 0; k < 3; ++k) {
      double M[3][3];
      for (int r = 0; r < 3; ++r)
        for (int c = 0; c < 3; ++c) M[r][c] = c == k ? b[r] : A[r][c];
      x[k] = det(M) / d;
    }
    return x;
  }
  std::vector<std::array<double, 3>> table_;
  double smallest_eigenvalue_ = 1;
};

}  // namespace geohazard::sph
