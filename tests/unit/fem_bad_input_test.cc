// Malformed FEM scenes and meshes: `geohazard run` must end with exit status 2, print a message
// naming the scene file, the key and the mesh file or group at fault, and write nothing. Each
// case runs the real binary in a fresh working directory, as bad_input_test.cc does for SPH.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;

namespace {

const std::string bad_scenes = std::string(GEOHAZARD_TEST_DATA) + "/scenes/bad";

struct FemBadCase {
  std::string name;
  std::string scene;                  ///< file in tests/scenes/bad
  std::vector<std::string> expected;  ///< substrings stderr must contain
};

void PrintTo(const FemBadCase& c, std::ostream* os) { *os << c.name; }

const std::vector<FemBadCase> cases = {
    {"unknown_material_group",
     "fem_unknown_material_group.prm",
     {"fem.materials", "no physical surface 'sand'", "k0_column.geo", "'soil'"}},
    {"unknown_boundary_group",
     "fem_unknown_boundary_group.prm",
     {"fem.boundaries", "'bottom'", "k0_column.geo", "'base'"}},
    {"missing_mesh", "fem_missing_mesh.prm", {"fem.mesh", "fem_nothere.geo", "not found"}},
    {"broken_mesh", "fem_broken_mesh.prm", {"fem.mesh", "fem_broken.geo", "line 3", "syntax"}},
    {"inverted_cell", "fem_inverted_cell.prm", {"fem.mesh", "fem_inverted.msh", "inverted"}},
    {"unmeshed_region",
     "fem_unmeshed_region.prm",
     {"fem.mesh", "fem_unmeshed.geo", "surface 2", "unmeshed region"}},
    {"nan_coordinate",
     "fem_nan_coordinate.prm",
     {"fem.mesh", "fem_nan_coordinate.msh", "node 2", "x coordinate nan"}},
    {"triangles", "fem_triangles.prm", {"fem.mesh", "fem_triangles.msh", "quadrilaterals"}},
    {"unknown_property", "fem_unknown_property.prm", {"fem.materials", "unknown property 'Ee'"}},
    {"unknown_support", "fem_unknown_support.prm", {"fem.boundaries", "'clamped'"}},
    {"material_without_properties",
     "fem_material_without_properties.prm",
     {"fem.materials", "'clay'", "no properties"}},
};

std::string read_text(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

class FemBadInput : public testing::TestWithParam<FemBadCase> {};

TEST_P(FemBadInput, ExitsWithStatus2NamingTheProblemAndWritesNothing) {
  const FemBadCase& c = GetParam();
  const fs::path root =
      fs::path(testing::TempDir()) / ("fem_bad_input-" + std::to_string(getpid())) / c.name;
  const fs::path work = root / "work";
  fs::remove_all(root);
  fs::create_directories(work);
  const std::string scene = bad_scenes + "/" + c.scene;
  const std::string cmd = "cd '" + work.string() + "' && '" + GEOHAZARD_BINARY + "' run '" +
                          scene + "' --output '" + (work / "out").string() + "' > '" +
                          (root / "stdout.txt").string() + "' 2> '" +
                          (root / "stderr.txt").string() + "'";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(fs::exists(root / "stdout.txt")) << cmd;
  const std::string err = read_text(root / "stderr.txt");
  ASSERT_TRUE(WIFEXITED(status)) << cmd << '\n' << err;
  EXPECT_EQ(WEXITSTATUS(status), 2) << cmd << '\n' << err;
  EXPECT_EQ(err.rfind("error: ", 0), 0u) << err;
  EXPECT_NE(err.find(c.scene), std::string::npos) << "the scene file is not named:\n" << err;
  for (const auto& e : c.expected)
    EXPECT_NE(err.find(e), std::string::npos) << "missing '" << e << "' in:\n" << err;
  EXPECT_TRUE(fs::is_empty(work)) << "something was written into " << work;
  std::error_code ec;
  fs::remove_all(root, ec);
}

INSTANTIATE_TEST_SUITE_P(Scenes, FemBadInput, testing::ValuesIn(cases),
                         [](const testing::TestParamInfo<FemBadCase>& p) { return p.param.name; });

/// The scene the malformed ones derive from passes, so that each fails for its one defect.
TEST(FemBadInputReference, ReferenceSceneIsValid) {
  const std::string cmd = std::string("'") + GEOHAZARD_BINARY + "' check '" + bad_scenes +
                          "/fem_reference.prm' > /dev/null 2>&1";
  const int status = std::system(cmd.c_str());
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0);
}

}  // namespace
