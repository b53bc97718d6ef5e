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

/// The instruction-set extensions the check knows: (identifier, name of __builtin_cpu_supports),
/// one list for the bits, the names and the processor's test.
#define GEOHAZARD_CPU_FEATURES(X)                                                               \
  X(sse4_2, "sse4.2")                                                                           \
  X(popcnt, "popcnt") X(avx, "avx") X(avx2, "avx2") X(fma, "fma") X(bmi, "bmi") X(bmi2, "bmi2") \
      X(avx512f, "avx512f") X(avx512dq, "avx512dq") X(avx512cd, "avx512cd")                     \
          X(avx512bw, "avx512bw") X(avx512vl, "avx512vl")

namespace cpu_bit {
#define GEOHAZARD_CPU_INDEX(id, name) id,
enum Index : unsigned { GEOHAZARD_CPU_FEATURES(GEOHAZARD_CPU_INDEX) count };
#undef GEOHAZARD_CPU_INDEX
}  // namespace cpu_bit

/// The extensions as bits.
enum CpuFeature : unsigned {
#define GEOHAZARD_CPU_BIT(id, name) cpu_##id = 1u << cpu_bit::id,
  GEOHAZARD_CPU_FEATURES(GEOHAZARD_CPU_BIT)
#undef GEOHAZARD_CPU_BIT
};

/// The extensions this binary was compiled to use (core/cpu_features.cc).
extern const unsigned build_cpu_features;
/// The extensions of the processor it runs on.
unsigned host_cpu_features();
/// Writes the names of the extensions in required but not in present, comma separated, to out
/// (at most size bytes with the terminating zero); returns how many are missing.
int missing_cpu_features(unsigned required, unsigned present, char* out, std::size_t size);

}  // namespace geohazard::core
