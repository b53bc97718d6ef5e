// Compiled with the build's instruction set: the predefined macros say what the compiler may use.
#include "core/cpu_check.h"

namespace geohazard::core {

extern const unsigned build_cpu_features = 0u
#ifdef __SSE4_2__
                                           | cpu_sse4_2
#endif
#ifdef __POPCNT__
                                           | cpu_popcnt
#endif
#ifdef __AVX__
                                           | cpu_avx
#endif
#ifdef __AVX2__
                                           | cpu_avx2
#endif
#ifdef __FMA__
                                           | cpu_fma
#endif
#ifdef __BMI__
                                           | cpu_bmi
#endif
#ifdef __BMI2__
                                           | cpu_bmi2
#endif
#ifdef __AVX512F__
                                           | cpu_avx512f
#endif
#ifdef __AVX512DQ__
                                           | cpu_avx512dq
#endif
#ifdef __AVX512CD__
                                           | cpu_avx512cd
#endif
#ifdef __AVX512BW__
                                           | cpu_avx512bw
#endif
#ifdef __AVX512VL__
                                           | cpu_avx512vl
#endif
    ;

}  // namespace geohazard::core
