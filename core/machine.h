#pragma once
/// Facts of the machine a run is on, for the checks that refuse work that cannot fit.
#include <unistd.h>

namespace geohazard::core {

/// Physical memory [bytes].
inline double physical_memory_bytes() {
  return double(sysconf(_SC_PHYS_PAGES)) * double(sysconf(_SC_PAGE_SIZE));
}

}  // namespace geohazard::core
