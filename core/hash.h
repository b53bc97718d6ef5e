#pragma once
/// Content hashes of a run's input and output files (run.json), so a user can tell whether two
/// runs started from the same mesh, state or scene: SHA-256 by OpenSSL, in the lower-case hex
/// form that `sha256sum` prints.

#include <string>

namespace geohazard::core {

/// SHA-256 of the bytes of a file; throws InputError naming the file when it cannot be read.
std::string sha256_file(const std::string& path);

/// SHA-256 of a byte string.
std::string sha256_text(const std::string& bytes);

}  // namespace geohazard::core
