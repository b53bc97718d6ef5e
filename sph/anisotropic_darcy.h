#pragma once
/// The pair weight of an anisotropic hydraulic conductivity in the pore flow's Laplacian
/// (sph/soil_pore_flow.cc).
///
/// A layered soil conducts k_h across gravity and k_v = a k_h along it:
///   K = k_h (I + (a - 1) g^ g^T).
/// Brookshaw's sum takes a pair weight M(e) in place of 2 k, with e = x_ij / r:
///   div(K grad phi)_i = sum_j V_j M(e_ij) (phi_i - phi_j) F_ij.
/// For a quadratic phi it gives K : grad grad phi if the second angular moment of M is that of
/// 2 K, whatever its higher moments. Espanol & Revenga's (d + 2) e.K.e - tr K has it, but it
/// is negative along the low-conductivity direction once k_h / k_v exceeds 3 in 2D (5/3 in 3D):
/// a negative pair weight lets a mode grow in the explicit sub-steps. The weight of the affine
/// map that takes K to k_h I,
///   M(e) = 2 det(K)^(-1/2) (e.K^-1.e)^(-(d+2)/2) = 2 k_h m(a, c^2),
///   m(a, c^2) = a^(-1/2) ((1 - c^2) + c^2 / a)^(-(d+2)/2),   c = e . g^,
/// has the moment of 2 K in the continuum and is positive for every a. On a lattice at
/// h = 1.5 dp its sum misses that moment by 6 % at a = 1/2 and 64 % at a = 1/10 (the weight
/// peaks in directions the few neighbours sample coarsely), so the weight is corrected on the
/// lattice, as the isotropic sum is normalised by its lattice moment:
///   w(a, c^2) = m(a, c^2) (alpha(a) (1 - c^2) + beta(a) c^2),
/// with alpha and beta such that the lattice's second moments across and along gravity are
/// exactly 1 and a times the isotropic one. Both stay positive (0.19 and 6.7 at a = 1/100). A
/// table over log a serves the pairs of two materials, whose a lies between theirs.
#include <algorithm>
#include <cmath>
#include <vector>

namespace geohazard::sph {

class AnisotropicWeight {
 public:
  /// The range of k_v / k_h the table covers.
  static constexpr double smallest_ratio = 1e-2, largest_ratio = 1e2;

  /// m(a, c^2) without the lattice correction.
  static double continuum(double a, double c2, int dim) {
    const double s = (1.0 - c2) + c2 / a;
    const double inverse = dim == 2 ? 1.0 / (s * s) : 1.0 / (s * s * std::sqrt(s));
    return inverse / std::sqrt(a);
  }

  /// Sets alpha(a) and beta(a) on the lattice of spacing dp in dim dimensions (gravity along
  /// the last axis) for the Laplacian's radial weight F(r) r^2 / (r^2 + eta2).
  template <class K>
  void calibrate(const K& kernel, double dp, double eta2) {
    constexpr int D = K::dimension;
    const int reach = static_cast<int>(std::ceil(kernel.support() / dp)) + 1;
    const double volume = std::pow(dp, D);
    alpha_.assign(points, 1.0);
    beta_.assign(points, 1.0);
    for (int p = 0; p < points; ++p) {
      const double a = ratio(p);
      // Second moments across (x_0^2) and along (x_last^2) gravity of the two parts
      // m (1 - c^2) and m c^2 of the weight, and of the isotropic weight.
      double h1 = 0, h2 = 0, v1 = 0, v2 = 0, iso = 0;
      for (int i = -reach; i <= reach; ++i)
        for (int k = (D == 3 ? -reach : 0); k <= (D == 3 ? reach : 0); ++k)
          for (int j = -reach; j <= reach; ++j) {
            if (i == 0 && j == 0 && k == 0) continue;
            const double r2 = (i * i + j * j + k * k) * dp * dp;
            const double r = std::sqrt(r2);
            if (r >= kernel.support()) continue;
            const double w = -volume * kernel.gradient_factor(r) * r2 / (r2 + eta2);
            const double c2 = j * j * dp * dp / r2, m = continuum(a, c2, D);
            const double across = i * i * dp * dp, along = j * j * dp * dp;
            h1 += w * m * (1 - c2) * across;
            h2 += w * m * c2 * across;
            v1 += w * m * (1 - c2) * along;
            v2 += w * m * c2 * along;
            iso += w * across;
          }
      const double det = h1 * v2 - h2 * v1;
      alpha_[p] = (iso * v2 - h2 * a * iso) / det;
      beta_[p] = (h1 * a * iso - v1 * iso) / det;
    }
  }

  /// w(a, c^2) for a in [smallest_ratio, largest_ratio] (calibrate first).
  double operator()(double a, double c2, int dim) const {
    const double t = (std::log(a) - log_lo) / step;
    const int p = std::min(points - 2, std::max(0, static_cast<int>(t)));
    const double f = std::min(1.0, std::max(0.0, t - p));
    const double alpha = alpha_[p] + f * (alpha_[p + 1] - alpha_[p]);
    const double beta = beta_[p] + f * (beta_[p + 1] - beta_[p]);
    return continuum(a, c2, dim) * (alpha * (1.0 - c2) + beta * c2);
  }

 private:
  static constexpr int points = 401;                    ///< over log a, a = 1 the middle one
  static constexpr double log_lo = -4.605170185988091;  // ln(1e-2)
  static constexpr double step = 2 * 4.605170185988091 / (points - 1);
  static double ratio(int p) { return std::exp(log_lo + p * step); }
  std::vector<double> alpha_, beta_;
};

}  // namespace geohazard::sph
