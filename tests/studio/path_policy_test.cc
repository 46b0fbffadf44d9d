#include "studio/path_policy.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "core/error.h"
#include "core/paths.h"
#include "support/error_id.h"
#include "support/temp_dir.h"

namespace gesture::studio {
namespace {

namespace fs = std::filesystem;

TEST(PathPolicyTest, ResolvesInsideRootsAndRefusesTheRest) {
  const std::string dir = testing::TempDir("studio");
  const PathPolicy paths({DataRoot(), dir + "/out"});
  EXPECT_EQ(paths.Resolve("animations/library.json", "mapping"),
            fs::canonical(DataPath("animations/library.json")).string());
  EXPECT_EQ(paths.Resolve(dir + "/out/new/library.json", "mapping"),
            fs::canonical(dir).string() + "/out/new/library.json");
  EXPECT_EQ(testing::ErrorId([&] { paths.Resolve("/etc/passwd", "mapping"); }), "studio.path");
  EXPECT_EQ(testing::ErrorId([&] { paths.Resolve("animations/../../../etc/passwd", "mapping"); }), "studio.path");
  EXPECT_EQ(testing::ErrorId([&] { paths.Resolve(dir + "/outside.json", "mapping"); }), "studio.path");
  EXPECT_EQ(testing::ErrorId([&] { paths.Resolve("", "mapping"); }), "studio.path");
  EXPECT_EQ(testing::ErrorId([&] { paths.Resolve(std::string("animations/a\0b", 14), "mapping"); }), "studio.path");
  try {
    paths.Resolve("/etc/passwd", "model");
  } catch (const Error& e) {
    EXPECT_EQ(e.where().field, "model");
    EXPECT_NE(e.message().find("--root"), std::string::npos) << e.message();
  }
}

TEST(PathPolicyTest, ASymbolicLinkOutOfARootIsOutside) {
  const std::string dir = testing::TempDir("studio");
  fs::create_directories(dir + "/out");
  fs::create_symlink("/etc", dir + "/out/etc");
  const PathPolicy paths({dir + "/out"});
  EXPECT_EQ(testing::ErrorId([&] { paths.Resolve(dir + "/out/etc/passwd", "mapping"); }), "studio.path");
  // A root is not a prefix match on names: /x/out2 is not inside /x/out.
  EXPECT_EQ(testing::ErrorId([&] { paths.Resolve(dir + "/out2/a.json", "mapping"); }), "studio.path");
}

TEST(PathPolicyTest, ResolveInsideFolderRefusesALinkOutOfTheFolder) {
  const std::string dir = testing::TempDir("studio");
  fs::create_directories(dir + "/render/A");
  fs::create_symlink("/etc/passwd", dir + "/render/passwd.json");
  EXPECT_EQ(ResolveInsideFolder(dir + "/render", "A/video.mp4"), fs::canonical(dir).string() + "/render/A/video.mp4");
  EXPECT_EQ(testing::ErrorId([&] { ResolveInsideFolder(dir + "/render", "passwd.json"); }), "studio.path");
  EXPECT_EQ(testing::ErrorId([&] { ResolveInsideFolder(dir + "/render", "../x"); }), "studio.path");
}

TEST(PathPolicyTest, JoinSafeRelativeRefusesTraversalAndHiddenFiles) {
  EXPECT_EQ(JoinSafeRelative("/r/7", "A/video.mp4"), "/r/7/A/video.mp4");
  for (const std::string bad : {"../x", "a/../../x", "./a", ".staging-12/timing.json", "a//b", "", "a\\b", "/etc"})
    EXPECT_EQ(testing::ErrorId([&] { JoinSafeRelative("/r/7", bad); }), "studio.path") << bad;
}

}  // namespace
}  // namespace gesture::studio
