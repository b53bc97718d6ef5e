#pragma once
/// The one logger of a run: messages go to stderr (rank 0 only in MPI runs), warnings are kept
/// so that the run manifest can list them with their reason.

#include <string>
#include <vector>

namespace geohazard::core {

class Log {
 public:
  /// quiet: warnings only (`--quiet`); normal: and the informational lines; verbose: and
  /// the details (`--verbose`).
  enum class Level { quiet = 0, normal = 1, verbose = 2 };

  static void set_level(Level level);
  static Level level();
  /// Informational line, printed at normal level and above.
  static void info(const std::string& message);
  /// Detail line, printed at verbose level only.
  static void detail(const std::string& message);
  /// Warning: printed always and kept for run.json.
  static void warning(const std::string& message);
  /// Warnings issued since the last clear, in order.
  static const std::vector<std::string>& warnings();
  static void clear_warnings();
};

}  // namespace geohazard::core
