#pragma once
/// The processor check of a geohazard binary: a build compiled for an instruction set
/// (`GEOHAZARD_ARCH`, by default x86-64-v3, or the build machine's with GEOHAZARD_NATIVE) refuses
/// to start on a processor without it, with exit status 2 and the missing instructions named,
/// instead of dying on an illegal instruction somewhere in a run.
///
/// core/cpu_check.cc is compiled for the baseline x86-64 and checks before any other static
/// initialiser of the program runs (constructor priority 101). It uses no C++ library code, since
/// an inline function shared with the files compiled for the build's instruction set could be
/// the copy the linker keeps.
#include <cstddef>

namespace geohazard::core {

/// The instruction-set extensions the check knows, as bits.
enum CpuFeature : unsigned {
  cpu_sse4_2 = 1u << 0,
  cpu_popcnt = 1u << 1,
  cpu_avx = 1u << 2,
  cpu_avx2 = 1u << 3,
  cpu_fma = 1u << 4,
  cpu_bmi = 1u << 5,
  cpu_bmi2 = 1u << 6,
  cpu_avx512f = 1u << 7,
  cpu_avx512dq = 1u << 8,
  cpu_avx512cd = 1u << 9,
  cpu_avx512bw = 1u << 10,
  cpu_avx512vl = 1u << 11,
};

/// The extensions this binary was compiled to use (core/cpu_features.cc).
extern const unsigned build_cpu_features;
/// The extensions of the processor it runs on.
unsigned host_cpu_features();
/// Writes the names of the extensions in required but not in present, comma separated, to out
/// (at most size bytes with the terminating zero); returns how many are missing.
int missing_cpu_features(unsigned required, unsigned present, char* out, std::size_t size);

}  // namespace geohazard::core
