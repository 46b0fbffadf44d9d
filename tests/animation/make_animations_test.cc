// gesture_make_animations regenerates the shipped library: the committed animations/*.json must be exactly what
// the clip designs in src/animation/make_animations.cc produce, so a design change cannot be forgotten in the
// files (or a hand edit of a file be lost at the next regeneration).
#include <gtest/gtest.h>

#include <filesystem>
#include <set>
#include <string>

#include "core/file_util.h"
#include "core/paths.h"
#include "core/subprocess.h"
#include "support/temp_dir.h"

namespace gesture {
namespace {

namespace fs = std::filesystem;

std::set<std::string> JsonFiles(const fs::path& dir, bool with_schemas) {
  std::set<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    const bool schema = name.size() > 12 && name.ends_with(".schema.json");
    if (entry.path().extension() == ".json" && (with_schemas || !schema)) names.insert(name);
  }
  return names;
}

TEST(MakeAnimationsTest, RegeneratesTheShippedLibraryByteForByte) {
  const std::string out = testing::TempDir("make_animations");
  const ProcessResult r =
      RunProcess({GESTURE_MAKE_ANIMATIONS, out, DataPath("robots/haru/haru.urdf")}, /*merge_stderr=*/true);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(r.output, "") << "every clip passes validation";
  const fs::path shipped = DataPath("animations");
  const std::set<std::string> made = JsonFiles(out, true);
  EXPECT_EQ(made, JsonFiles(shipped, false));
  EXPECT_EQ(made.size(), 8u * 3u * 2u + 2u);  // emotions x bins x variants, the idle clip, library.json
  for (const std::string& name : made) {
    EXPECT_EQ(ReadFile(out + "/" + name), ReadFile((shipped / name).string()))
        << name << " differs from the shipped file; regenerate with: "
        << "build/src/animation/gesture_make_animations animations robots/haru/haru.urdf";
  }
}

TEST(MakeAnimationsTest, UsageAndErrors) {
  const ProcessResult usage = RunProcess({GESTURE_MAKE_ANIMATIONS}, true);
  EXPECT_EQ(usage.exit_code, 2);
  EXPECT_EQ(usage.output, "usage: gesture_make_animations OUT_DIR URDF\n");
  const std::string out = testing::TempDir("make_animations");
  const ProcessResult missing = RunProcess({GESTURE_MAKE_ANIMATIONS, out, "/nonexistent/haru.urdf"}, true);
  EXPECT_EQ(missing.exit_code, 1);
  EXPECT_EQ(missing.output, "[gesture.io.read] /nonexistent/haru.urdf: cannot open file: No such file or directory\n");
  EXPECT_TRUE(fs::is_empty(out)) << "nothing is written before the robot is read";
}

}  // namespace
}  // namespace gesture
