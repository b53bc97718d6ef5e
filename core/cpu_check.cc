// Compiled for the baseline x86-64 (core/CMakeLists.txt): it must run on any processor.
#include "core/cpu_check.h"

#include <unistd.h>

#include <cstdio>

namespace geohazard::core {

namespace {
struct Named {
  unsigned bit;
  const char* name;
};
#define GEOHAZARD_CPU_NAMED(id, name) {cpu_##id, name},
constexpr Named names[] = {GEOHAZARD_CPU_FEATURES(GEOHAZARD_CPU_NAMED)};
#undef GEOHAZARD_CPU_NAMED
}  // namespace

unsigned host_cpu_features() {
  unsigned f = 0;
#if defined(__x86_64__) || defined(__i386__)
  __builtin_cpu_init();
#define GEOHAZARD_CPU_TEST(id, name) \
  if (__builtin_cpu_supports(name)) f |= cpu_##id;
  GEOHAZARD_CPU_FEATURES(GEOHAZARD_CPU_TEST)
#undef GEOHAZARD_CPU_TEST
#endif
  return f;
}

int missing_cpu_features(unsigned required, unsigned present, char* out, std::size_t size) {
  int missing = 0;
  std::size_t used = 0;
  if (size > 0) out[0] = '\0';
  for (const Named& n : names) {
    if (!(required & n.bit) || (present & n.bit)) continue;
    if (used < size) {
      const int w = std::snprintf(out + used, size - used, "%s%s", missing ? ", " : "", n.name);
      if (w > 0) used += static_cast<std::size_t>(w);
    }
    ++missing;
  }
  return missing;
}

namespace {
/// Before every other static initialiser of the program: exit 2 on a processor that lacks an
/// instruction the build may use.
__attribute__((constructor(101))) void check_processor() {
  char missing[256];
  if (missing_cpu_features(build_cpu_features, host_cpu_features(), missing, sizeof missing) == 0)
    return;
  std::fprintf(stderr,
               "error: this processor lacks instructions this geohazard binary was compiled to "
               "use (%s); rebuild it on this machine with -DGEOHAZARD_NATIVE=ON, or with "
               "-DGEOHAZARD_ARCH set to a level it has (e.g. x86-64-v2)\n",
               missing);
  _exit(2);
}
}  // namespace

}  // namespace geohazard::core
