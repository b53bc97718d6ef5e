#pragma once
/// Errors that end a run with a defined exit status.
///
/// Input errors (a scene key, a value, a file the user gave) are always-on checks and end the run
/// with exit status 2; numerical failures found by the stability watch end it with status 3.
/// Internal invariants are debug asserts and never use these types.

#include <stdexcept>
#include <string>

namespace geohazard::core {

/// Exit statuses of the `geohazard` command: 2 bad input, 3 a numerical failure (and any failure that
/// is not the input's: out of memory, a library error), 4 a verification case that misses its
/// target. No path ends in 1.
enum ExitStatus : int {
  exit_ok = 0,
  exit_bad_input = 2,
  exit_numerical = 3,
  exit_target_missed = 4
};

/// Bad input: the message names the file, the line or key, the value and what was expected.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
  /// Builds "FILE: key 'KEY': MESSAGE" (file or key may be empty).
  InputError(const std::string& file, const std::string& key, const std::string& message);
};

/// A run stopped by SIGINT/SIGTERM (core/progress.h) in a stage that cannot checkpoint: the
/// scene ends with status 128 + signal after writing run.json.
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(const std::string& message) : std::runtime_error(message) {}
};

/// Numerical failure: blow-up, NaN, negative density; the message holds step, particle and field.
class NumericalError : public std::runtime_error {
 public:
  explicit NumericalError(const std::string& message) : std::runtime_error(message) {}
};

/// A library's exception text as one line for the user. deal.II's exceptions carry a block of
/// lines (the source line and function of the library, the violated condition, "Additional
/// information"): what is kept is the additional information (or the condition), prefixed
/// "deal.II: ". Any other text has its line breaks and runs of blanks folded into single spaces.
std::string one_line_message(const std::string& what);

}  // namespace geohazard::core
