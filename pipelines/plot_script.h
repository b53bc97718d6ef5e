#pragma once
/// The plotting scripts of scripts/ (matplotlib), run on a folder of tables.

#include <string>

namespace geohazard::pipelines {

/// Runs scripts/NAME on dir with the python found at configure time (or $GEOHAZARD_PYTHON); a
/// failure (no python or matplotlib) is a warning naming the command, not an error.
void run_plot_script(const std::string& name, const std::string& dir);

}  // namespace geohazard::pipelines
