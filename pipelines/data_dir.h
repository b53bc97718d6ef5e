#pragma once
/// Where a geohazard binary finds its example scenes, meshes and plot scripts.
#include <string>

namespace geohazard::pipelines {

/// <prefix>/share/geohazard beside an installed binary (`cmake --install`: <prefix>/bin/geohazard),
/// else the source tree the binary was built from.
const std::string& data_dir();

/// The scene a command line names: the file itself if it exists, else, for a bare name such as
/// `dam-break` or `dam-break.prm`, the example scene of that name under data_dir() (with a log
/// line saying so); a name that is neither is returned unchanged (the scene reader reports it).
std::string resolve_scene(const std::string& name);

}  // namespace geohazard::pipelines
