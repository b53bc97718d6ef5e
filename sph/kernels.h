#pragma once
/// SPH smoothing kernels with support 2h, in 2D and 3D.
///
/// `w(r)` is W(r, h); `gradient_factor(r)` is (1/r) dW/dr, so that grad_i W_ij = factor * x_ij with
/// x_ij = x_i - x_j. Both are evaluated in the pair loop, so they are inline and branch-light.

#include <algorithm>
#include <cmath>
#include <string>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace geohazard::sph {

/// Wendland C2 (Wendland 1995; Dehnen & Aly 2012 normalisation): W = alpha_d (1 - q/2)^4 (2q + 1).
template <int dim>
struct WendlandC2 {
  static constexpr const char* name = "wendland_c2";
  static constexpr int dimension = dim;
  explicit WendlandC2(double h_)
      : h(h_),
        alpha_d(dim == 2 ? 7.0 / (4.0 * M_PI * h_ * h_) : 21.0 / (16.0 * M_PI * h_ * h_ * h_)),
        inv_h(1.0 / h_),
        grad_coefficient(-5.0 * alpha_d / (h_ * h_)) {}
  double support() const { return 2.0 * h; }
  // Branch-free so that the pair loops vectorise: (1 - q/2) clipped at 0 is zero past the support.
  double w(double r) const {
    const double q = r * inv_h;
    const double a = std::max(0.0, 1.0 - 0.5 * q);
    const double a2 = a * a;
    return alpha_d * a2 * a2 * (2.0 * q + 1.0);
  }
  double gradient_factor(double r) const {
    const double a = std::max(0.0, 1.0 - 0.5 * r * inv_h);
    return grad_coefficient * a * a * a;
  }
#if defined(__AVX2__)
  /// The same for four distances (sph/pair_simd.h).
  __m256d gradient_factor(__m256d r) const {
    const __m256d a = _mm256_max_pd(
        _mm256_setzero_pd(), _mm256_set1_pd(1.0) - _mm256_set1_pd(0.5) * r * _mm256_set1_pd(inv_h));
    return _mm256_set1_pd(grad_coefficient) * a * a * a;
  }
#endif
  double h, alpha_d, inv_h, grad_coefficient;
};

/// Cubic B-spline (Monaghan & Lattanzio 1985).
template <int dim>
struct CubicSpline {
  static constexpr const char* name = "cubic_spline";
  static constexpr int dimension = dim;
  explicit CubicSpline(double h_)
      : h(h_),
        alpha_d(dim == 2 ? 10.0 / (7.0 * M_PI * h_ * h_) : 1.0 / (M_PI * h_ * h_ * h_)),
        inv_h(1.0 / h_) {}
  double support() const { return 2.0 * h; }
  // Written with selects rather than early returns so that the pair loops vectorise.
  double w(double r) const {
    const double q = r * inv_h;
    const double a = std::max(0.0, 2.0 - q);
    const double inner = alpha_d * (1.0 - 1.5 * q * q + 0.75 * q * q * q);
    return q < 1.0 ? inner : alpha_d * 0.25 * a * a * a;
  }
  double gradient_factor(double r) const {
    const double q = r * inv_h;
    // dW/dq / (h r) = dW/dq / (h^2 q); the q < 1 branch has dW/dq = q (-3 + 2.25 q), finite at 0.
    const double inner = alpha_d * (-3.0 + 2.25 * q) * inv_h * inv_h;
    const double a = std::max(0.0, 2.0 - q);
    const double outer = -0.75 * alpha_d * a * a * inv_h * inv_h / std::max(q, 1.0);
    return q < 1.0 ? inner : outer;
  }
  double h, alpha_d, inv_h;
};

/// The kernels a scene can select by name.
enum class KernelType { wendland_c2, cubic_spline };
KernelType kernel_type(const std::string& name);

}  // namespace geohazard::sph
