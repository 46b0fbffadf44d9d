#include "studio/clip_editor.h"

#include <gtest/gtest.h>

#include <filesystem>

#include "animation/clip.h"
#include "core/file_util.h"
#include "core/paths.h"
#include "support/error_id.h"
#include "support/temp_dir.h"

namespace gesture::studio {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A copy of the shipped mapping in a temporary folder, loaded against the shipped URDF.
struct MappingCopy {
  std::string dir;
  animation::Library library;
};

MappingCopy CopyMapping() {
  const std::string dir = testing::TempDir("studio") + "/animations";
  fs::copy(DataPath("animations"), dir, fs::copy_options::recursive);
  return {dir, animation::LoadLibrary(
                   {.index_path = dir + "/library.json", .urdf_path = DataPath("robots/haru/haru.urdf")})};
}

TEST(ClipEditorTest, ListsTheMappingWithEachClipsSlots) {
  const MappingCopy m = CopyMapping();
  const json listing = MappingForEditor(m.library);
  EXPECT_EQ(listing["slots"]["joy"]["high"], json({"joy_high", "joy_high_b"}));
  bool found = false;
  for (const json& c : listing["clips"]) {
    if (c["name"] != "joy_mid") continue;
    found = true;
    EXPECT_EQ(c["slots"], json({"joy/mid"}));
    EXPECT_EQ(c["authored_for"], "joy/mid");
  }
  EXPECT_TRUE(found);
}

TEST(ClipEditorTest, GivesTheCurvesThePlayerSamples) {
  const MappingCopy m = CopyMapping();
  const json clip = ClipForEditor(m.library, "joy_high", 100.0);
  EXPECT_EQ(clip["stroke_joint"], "neck_pitch");
  const json& times = clip["sample_times"];
  EXPECT_EQ(times.size(), 121u);  // 1.2 s at 100 Hz, both ends
  const animation::Clip loaded = animation::LoadClip(m.dir + "/joy_high.json");
  const json& track = clip["tracks"][0];
  EXPECT_EQ(track["joint"], loaded.tracks()[0].joint);
  EXPECT_DOUBLE_EQ(track["curve"][40].get<double>(), loaded.tracks()[0].ValueAt(times[40].get<double>()));
  EXPECT_LT(track["lower"].get<double>(), track["upper"].get<double>());
  EXPECT_EQ(clip["document"]["name"], "joy_high");
  EXPECT_EQ(testing::ErrorId([&] { ClipForEditor(m.library, "no_such_clip"); }), "studio.clip");
}

TEST(ClipEditorTest, ShippedClipsRoundTripToTheSameBytes) {
  // A save rewrites the whole file; for an unedited clip that must be the file itself.
  for (const auto& entry : fs::directory_iterator(DataPath("animations"))) {
    const std::string path = entry.path().string();
    if (entry.path().extension() != ".json" || animation::IsLibraryIndex(ReadFile(path))) continue;
    if (path.find("schema") != std::string::npos) continue;
    EXPECT_EQ(animation::ClipFileText(animation::LoadClip(path)), ReadFile(path)) << path;
  }
}

TEST(ClipEditorTest, SavesAValidEditAndMovesTheStrokeSyncToThePeak) {
  const MappingCopy m = CopyMapping();
  const PathPolicy paths({m.dir});
  json doc = ClipForEditor(m.library, "joy_high")["document"];
  doc["tracks"][0]["keys"][2]["time_s"] = 0.45;  // the neck's stroke key 50 ms later
  doc["tracks"][0]["keys"][3]["time_s"] = 0.65;
  const SavedClip saved = SaveEditedClip(m.library, "joy_high", doc, {.stroke_follows_peak = true}, paths);
  EXPECT_DOUBLE_EQ(saved.clip.sync().stroke, 0.45);
  const animation::Clip reread = animation::LoadClip(m.dir + "/joy_high.json");
  EXPECT_DOUBLE_EQ(reread.tracks()[0].keys[2].time_s, 0.45);
  EXPECT_DOUBLE_EQ(reread.sync().stroke, 0.45);
  EXPECT_EQ(ReadFile(m.dir + "/joy_high.json"), animation::ClipFileText(reread));
}

TEST(ClipEditorTest, RefusesAnEditLintWouldRejectAndWritesNothing) {
  const MappingCopy m = CopyMapping();
  const PathPolicy paths({m.dir});
  const std::string before = ReadFile(m.dir + "/joy_high.json");
  json doc = ClipForEditor(m.library, "joy_high")["document"];
  doc["tracks"][0]["keys"][2]["value"] = 3.0;  // beyond neck_pitch's limit
  try {
    SaveEditedClip(m.library, "joy_high", doc, {}, paths);
    ADD_FAILURE() << "saved an out-of-limit clip";
  } catch (const ClipRejected& e) {
    EXPECT_EQ(e.id(), "studio.clip_invalid");
    ASSERT_FALSE(e.issues().empty());
    EXPECT_EQ(e.issues().front().id(), "clip.position_limit");
  }
  json renamed = ClipForEditor(m.library, "joy_high")["document"];
  renamed["name"] = "joy_other";
  EXPECT_EQ(testing::ErrorId([&] { SaveEditedClip(m.library, "joy_high", renamed, {}, paths); }), "studio.clip");
  json broken = ClipForEditor(m.library, "joy_high")["document"];
  broken["tracks"][0]["keys"][2]["time_s"] = "soon";
  EXPECT_EQ(testing::ErrorId([&] { SaveEditedClip(m.library, "joy_high", broken, {}, paths); }), "clip.type");
  // A mapping whose clips lie outside the studio's roots cannot be written through it.
  EXPECT_EQ(testing::ErrorId([&] { SaveEditedClip(m.library, "joy_high", doc, {}, PathPolicy({DataRoot()})); }),
            "studio.path");
  EXPECT_EQ(ReadFile(m.dir + "/joy_high.json"), before);
}

}  // namespace
}  // namespace gesture::studio
