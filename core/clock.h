#pragma once
/// Wall-clock timing of the stages and their phases.

#include <chrono>

namespace geohazard::core {

/// Seconds of wall time since t0 (steady clock).
inline double seconds_since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace geohazard::core
