#pragma once
// Helpers of the FEM stage tests: MPI for the test process, scene folders, scratch folders.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "core/parameters.h"
#include "../mpi_environment.h"
#include "fem_init/fem_stage.h"
#include "pipelines/scene.h"

namespace geohazard::testing_support {

/// A fresh, empty directory TempDir()/test/name for the output of one test.
inline std::string scratch_dir(const std::string& test, const std::string& name) {
  const std::filesystem::path dir = std::filesystem::path(testing::TempDir()) / test / name;
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir.string();
}

inline std::string scenes_dir() { return std::string(GEOHAZARD_SOURCE_DIR) + "/pipelines/scenes"; }
inline std::string bad_scenes_dir() { return std::string(GEOHAZARD_TEST_DATA) + "/scenes/bad"; }

}  // namespace geohazard::testing_support
