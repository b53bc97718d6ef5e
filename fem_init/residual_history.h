#pragma once
/// Recognises an exact cycle of the Newton iterations of the elasto-plastic loading
/// (fem_init/elastoplastic.h); free of deal.II.

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

namespace geohazard::fem_init {

/// The residual norms of the last Newton iterations, newest first, and whether a new one repeats
/// one of them: an iteration that returns exactly to an earlier residual has entered a cycle
/// (points at the rim of the plastic zone flipping between elastic and plastic and back, which
/// psi = 0 makes exact) and cannot converge, however many iterations follow.
class ResidualHistory {
 public:
  static constexpr std::size_t longest_cycle = 4;
  /// Relative difference below which two residuals count as the same.
  static constexpr double tolerance = 1e-10;
  /// True if r repeats one of the last longest_cycle residuals (periods 1 to 4); records r.
  bool repeats(double r);

 private:
  std::array<double, longest_cycle> recent_{-1, -1, -1, -1};
};

inline bool ResidualHistory::repeats(double r) {
  bool repeated = false;
  for (const double earlier : recent_)
    repeated = repeated || (earlier >= 0 && std::abs(r - earlier) <= tolerance * r);
  std::copy_backward(recent_.begin(), recent_.end() - 1, recent_.end());
  recent_[0] = r;
  return repeated;
}

}  // namespace geohazard::fem_init
