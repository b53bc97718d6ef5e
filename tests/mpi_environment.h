#pragma once
// Finalises MPI after the tests of a process (the fem stage starts it on first use); shared by
// the unit and the verification tests of the FEM stage.
#include <gtest/gtest.h>

#include "fem_init/fem_stage.h"

namespace geohazard::testing_support {

class MpiEnvironment : public testing::Environment {
 public:
  void TearDown() override { fem_init::finalize_mpi(); }
};

}  // namespace geohazard::testing_support
