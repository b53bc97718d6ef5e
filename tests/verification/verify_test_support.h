#pragma once
// Helpers shared by the verification tests.

#include <gtest/gtest.h>

#include <string>

#include "pipelines/verify/verification.h"

namespace geohazard::testing_support {

/// Options of a verification driver run from a test: the project's scenes, a scratch output
/// folder named after the case, no plots.
inline pipelines::VerifyOptions verify_options(const std::string& name) {
  pipelines::VerifyOptions o;
  o.output_dir = testing::TempDir() + "/" + name;
  o.scenes_dir = std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes";
  o.plots = false;
  return o;
}

}  // namespace geohazard::testing_support
