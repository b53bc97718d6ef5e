#include "pipelines/data_dir.h"

#include <filesystem>
#include <system_error>

#include "core/log.h"

#ifndef GEOHAZARD_SOURCE_DIR
#define GEOHAZARD_SOURCE_DIR "."
#endif

namespace geohazard::pipelines {

namespace fs = std::filesystem;

const std::string& data_dir() {
  static const std::string dir = [] {
    std::error_code ec;
    const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
    if (!ec) {
      const fs::path installed = exe.parent_path().parent_path() / "share" / "geohazard";
      if (fs::is_directory(installed / "pipelines" / "scenes", ec)) return installed.string();
    }
    return std::string(GEOHAZARD_SOURCE_DIR);
  }();
  return dir;
}

std::string resolve_scene(const std::string& name) {
  std::error_code ec;
  // A file of that name here is the scene; a directory is not (a run's output is often named
  // after its scene), so the example of the name is taken over it.
  if (name.empty() || fs::is_regular_file(name, ec) || fs::path(name).has_parent_path())
    return name;
  const fs::path examples = fs::path(data_dir()) / "pipelines" / "scenes";
  for (const fs::path& p : {examples / name, examples / (name + ".prm")})
    if (fs::is_regular_file(p, ec)) {
      core::Log::info("scene '" + name + "': the example scene " + p.string());
      return p.string();
    }
  return name;
}

}  // namespace geohazard::pipelines
