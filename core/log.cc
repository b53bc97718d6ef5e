#include "core/log.h"

#include <cstdlib>
#include <iostream>
#include <mutex>

namespace geohazard::core {

namespace {
/// The MPI rank from the launcher's environment (Open MPI, MPICH, PMIx): known before MPI is
/// started, and without MPI in core. 0 outside a parallel launch.
int launcher_rank() {
  for (const char* name : {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"})
    if (const char* value = std::getenv(name)) return std::atoi(value);
  return 0;
}
/// Only rank 0 prints; the other ranks print only the errors of main().
const bool g_prints = launcher_rank() == 0;
Log::Level g_level = Log::Level::normal;
std::vector<std::string> g_warnings;
std::mutex g_mutex;
}  // namespace

void Log::set_level(Level level) { g_level = level; }
Log::Level Log::level() { return g_level; }

void Log::info(const std::string& message) {
  if (g_level < Level::normal || !g_prints) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  std::cerr << message << '\n';
}

void Log::detail(const std::string& message) {
  if (g_level < Level::verbose || !g_prints) return;
  std::lock_guard<std::mutex> lock(g_mutex);
  std::cerr << message << '\n';
}

void Log::warning(const std::string& message) {
  std::lock_guard<std::mutex> lock(g_mutex);
  g_warnings.push_back(message);
  if (g_prints) std::cerr << "warning: " << message << '\n';
}

const std::vector<std::string>& Log::warnings() { return g_warnings; }
void Log::clear_warnings() { g_warnings.clear(); }

}  // namespace geohazard::core
