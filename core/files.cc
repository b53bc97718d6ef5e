#include "core/files.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "core/error.h"

namespace fs = std::filesystem;

namespace geohazard::core {

std::string temporary_name(const std::string& path) { return path + ".tmp"; }

void commit_file(const std::string& temporary, const std::string& path) {
  if (std::rename(temporary.c_str(), path.c_str()) != 0) {
    const std::string reason = std::strerror(errno);
    std::remove(temporary.c_str());  // no temporary is left behind after an error
    throw std::runtime_error("cannot rename " + temporary + " to " + path + ": " + reason);
  }
}

void write_file_atomically(const std::string& path, const std::string& content) {
  const std::string tmp = temporary_name(path);
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + path + ": " + std::strerror(errno));
    out << content;
    out.flush();
    if (!out) {
      const std::string reason = std::strerror(errno);
      out.close();
      std::remove(tmp.c_str());  // a full disk leaves the earlier file and no temporary
      throw std::runtime_error("writing " + path + " failed: " + reason);
    }
  }
  commit_file(tmp, path);
}

namespace {
fs::path nearest_existing_ancestor(fs::path p) {
  p = fs::absolute(p);
  std::error_code ec;
  while (!p.empty() && !fs::exists(p, ec)) {
    if (p == p.parent_path()) break;
    p = p.parent_path();
  }
  return p;
}
}  // namespace

void check_output_directory(const std::string& directory, bool overwrite, bool restart) {
  std::error_code ec;
  const fs::path dir(directory);
  (void)fs::status(dir, ec);
  if (ec == std::errc::filename_too_long)
    throw InputError("output directory " + directory +
                     ": the path or one of its names is too long for the file system");
  if (fs::exists(dir, ec)) {
    if (!fs::is_directory(dir, ec))
      throw InputError("output directory " + directory + " exists and is not a directory");
    if (access(directory.c_str(), W_OK | X_OK) != 0)
      throw InputError("output directory " + directory + " is not writable (permission denied)");
    if (!restart && !overwrite && !fs::is_empty(dir, ec))
      throw InputError("output directory " + directory +
                       " exists and is not empty; pass --overwrite to replace its contents or "
                       "choose another --output");
    return;
  }
  const fs::path ancestor = nearest_existing_ancestor(dir);
  if (!fs::is_directory(ancestor, ec))
    throw InputError("output directory " + directory + ": " + ancestor.string() +
                     " is not a directory");
  if (access(ancestor.c_str(), W_OK | X_OK) != 0)
    throw InputError("output directory " + directory + " cannot be created: " +
                     ancestor.string() + " is not writable (permission denied)");
}

void create_output_directory(const std::string& directory) {
  std::error_code ec;
  fs::create_directories(directory, ec);
  if (ec) throw InputError("cannot create output directory " + directory + ": " + ec.message());
}

}  // namespace geohazard::core
