// The sections a scene uses (pipelines/scene.h): run.json and `check` list the keys of the
// scene's stages and modules only, so a water scene shows no FEM or soil keys.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "fem_test_support.h"
#include "pipelines/scene.h"
#include "test_support.h"

using namespace geohazard;

namespace {
bool listed(const std::vector<std::string>& sections, const std::string& s) {
  return std::find(sections.begin(), sections.end(), s) != sections.end();
}
}  // namespace

TEST(SceneSections, AWaterSceneUsesNoFemOrSoilKeys) {
  const pipelines::Scene scene(testing_support::scenes_dir() + "/dam-break.prm", {});
  const auto sections = scene.used_sections();
  for (const char* s : {"scene", "sph", "sph.water", "geometry", "output", "probes"})
    EXPECT_TRUE(listed(sections, s)) << s;
  for (const auto& s : sections) {
    EXPECT_NE(s.rfind("fem", 0), 0u) << s;
    EXPECT_NE(s, "sph.soil");
  }
  EXPECT_TRUE(scene.uses("sph.water.density"));
  EXPECT_TRUE(scene.uses("sph.dp"));
  EXPECT_FALSE(scene.uses("sph.soil.density"));
  EXPECT_FALSE(scene.uses("fem.mesh"));
  EXPECT_NE(scene.describe().find("sections: scene sph"), std::string::npos) << scene.describe();
}

TEST(SceneSections, ASoilSceneUsesItsModuleAndAFemSceneNoSphKeys) {
  const pipelines::Scene soil(testing_support::scenes_dir() + "/bui-collapse.prm", {});
  EXPECT_TRUE(listed(soil.used_sections(), "sph.soil"));
  EXPECT_FALSE(listed(soil.used_sections(), "sph.water"));
  const pipelines::Scene fem(testing_support::scenes_dir() + "/fem-k0-column.prm", {});
  const auto sections = fem.used_sections();
  EXPECT_TRUE(listed(sections, "fem"));
  EXPECT_TRUE(listed(sections, "scene"));
  for (const auto& s : sections)
    EXPECT_TRUE(s == "scene" || s.rfind("fem", 0) == 0) << s;
}

TEST(SceneSections, RunJsonListsOnlyTheUsedSections) {
  const std::string dir = testing::TempDir() + "/scene-sections";
  std::filesystem::remove_all(dir);
  pipelines::Scene scene(testing_support::scenes_dir() + "/dam-break.prm",
                         {"sph.end_time=0.001", "sph.dp=0.1"});
  pipelines::RunOptions options;
  options.output_dir = dir;
  options.progress = false;
  ASSERT_EQ(scene.run(options), 0);
  std::ifstream in(dir + "/run.json");
  const auto manifest = nlohmann::json::parse(in);
  const auto& p = manifest.at("parameters");
  EXPECT_TRUE(p.contains("sph"));
  EXPECT_TRUE(p.at("sph").contains("water"));
  EXPECT_FALSE(p.at("sph").contains("soil"));
  EXPECT_FALSE(p.contains("fem"));
  EXPECT_EQ(p.at("sph").at("water").at("density"), "1000");
}
