#include "pipelines/plot_script.h"

#include <cstdlib>

#include "core/log.h"
#include "pipelines/data_dir.h"

#ifndef GEOHAZARD_PYTHON
#define GEOHAZARD_PYTHON "python3"
#endif

namespace geohazard::pipelines {

void run_plot_script(const std::string& name, const std::string& dir) {
  const std::string script = data_dir() + "/scripts/" + name;
  const char* env_python = std::getenv("GEOHAZARD_PYTHON");
  const std::string python = env_python ? env_python : GEOHAZARD_PYTHON;
  const std::string cmd = python + " \"" + script + "\" \"" + dir + "\"";
  if (std::system(cmd.c_str()) != 0)
    core::Log::warning("plotting failed (python3 with matplotlib needed): " + cmd);
}

}  // namespace geohazard::pipelines
