// The files a scene reads: includes (recursively) and asset files, as MuJoCo 2.x resolves them.
#include "sim/scene_files.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "support/temp_dir.h"

namespace gesture::sim {
namespace {

namespace fs = std::filesystem;

TEST(SceneFilesTest, TheShippedSceneAndTheRobotItIncludes) {
  const std::string dir = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/";
  EXPECT_EQ(SceneFiles(dir + "scene.xml"), (std::vector<std::string>{dir + "scene.xml", dir + "haru.xml"}));
}

TEST(SceneFilesTest, IncludesAndAssetsResolvedAsMujocoDoes) {
  const std::string dir = testing::TempDir("scene_files");
  fs::create_directories(dir + "/parts");
  fs::create_directories(dir + "/meshes");
  testing::WriteBytes(dir + "/scene.xml",
                      "<mujoco>\n  <!-- <include file=\"commented.xml\"/> -->\n"
                      "  <compiler meshdir='meshes'/>\n  <include file=\"parts/robot.xml\"/>\n"
                      "  <include file=\"parts/robot.xml\"/>\n  <include file=\"missing.xml\"/>\n</mujoco>\n");
  // an include's own includes are relative to the scene's folder, not to the including file's
  testing::WriteBytes(dir + "/parts/robot.xml",
                      "<mujoco><include file=\"parts/more.xml\"/><asset><mesh name=\"m\" file=\"head.stl\"/>"
                      "<texture name=\"t\" type=\"2d\" file=\"skin.png\"/></asset></mujoco>");
  testing::WriteBytes(dir + "/parts/more.xml", "<mujoco/>");
  testing::WriteBytes(dir + "/commented.xml", "<mujoco/>");
  testing::WriteBytes(dir + "/meshes/head.stl", "solid");
  testing::WriteBytes(dir + "/skin.png", "png");
  EXPECT_EQ(SceneFiles(dir + "/scene.xml"),
            (std::vector<std::string>{dir + "/scene.xml", dir + "/parts/robot.xml", dir + "/parts/more.xml",
                                      dir + "/meshes/head.stl", dir + "/skin.png"}));
}

TEST(SceneFilesTest, AMissingSceneIsListedAlone) {
  EXPECT_EQ(SceneFiles("/nonexistent/scene.xml"), (std::vector<std::string>{"/nonexistent/scene.xml"}));
}

}  // namespace
}  // namespace gesture::sim
