// A/B of two mappings on the same speech and predictions.
#include "mapping/compare.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "core/file_util.h"
#include "core/paths.h"
#include "render/video_writer.h"
#include "support/temp_dir.h"

namespace gesture::mapping {
namespace {

namespace fs = std::filesystem;

pipeline::RenderJob SmallJob() {
  pipeline::RenderJob job;
  job.text = "The huge wave crashed on the tiny boat.";
  job.emotion = Emotion::kSurprise;
  job.model = "baseline";
  job.render.width = 160;
  job.render.height = 120;
  job.render.quality = render::Quality::kDraft;
  job.progress = false;
  return job;
}

// B plays a recoloured copy of each surprise clip, every variant (same motion, magenta eyes, name <clip>_v2): every
// gesture changes clip while its stroke stays where it was.
std::string RecolouredMapping(const std::string& dir) {
  fs::copy(DataPath("animations"), dir + "/animations", fs::copy_options::recursive);
  nlohmann::json index = nlohmann::json::parse(ReadFile(dir + "/animations/library.json"));
  index["name"] = "surprise-magenta";
  for (const std::string bin : {"low", "mid", "high"}) {
    nlohmann::json files = nlohmann::json::array();  // every variant of the bin, in the same order
    for (const auto& file : index["clips"]["surprise"][bin]) {
      nlohmann::json clip = nlohmann::json::parse(ReadFile(dir + "/animations/" + file.get<std::string>()));
      const std::string name = clip["name"].get<std::string>() + "_v2";
      clip["name"] = name;
      for (auto& key : clip["eyes"]) key["rgb"] = {1.0, 0.2, 0.9};
      WriteFileAtomic(dir + "/animations/" + name + ".json", clip.dump(2));
      files.push_back(name + ".json");
    }
    index["clips"]["surprise"][bin] = files;
  }
  WriteFileAtomic(dir + "/animations/library.json", index.dump(2));
  return dir + "/animations/library.json";
}

TEST(CompareTest, SameMappingChangesNothing) {
  const std::string dir = testing::TempDir("mapping");
  pipeline::RenderJob job = SmallJob();
  job.video = false;
  const ComparisonResult r = CompareMappings(job, DataPath("animations/library.json"), dir);
  ASSERT_FALSE(r.changes.empty());
  EXPECT_EQ(r.changed, 0);
  for (const GestureChange& c : r.changes) {
    EXPECT_EQ(c.clip_a, c.clip_b);
    ASSERT_TRUE(c.stroke_delta_ms.has_value());
    EXPECT_DOUBLE_EQ(*c.stroke_delta_ms, 0.0) << "same speech, predictions and mapping must give the same strokes";
  }
  // Both sides used the same speech.
  EXPECT_EQ(ReadFile(dir + "/A/words.json"), ReadFile(dir + "/B/words.json"));
  EXPECT_EQ(ReadFile(dir + "/A/prediction.json"), ReadFile(dir + "/B/prediction.json"));
}

TEST(CompareTest, ADifferentMappingIsReportedPerGestureWithASideBySideVideo) {
  const std::string dir = testing::TempDir("mapping");
  const ComparisonResult r = CompareMappings(SmallJob(), RecolouredMapping(dir), dir + "/ab");
  EXPECT_EQ(r.mapping_a, "haru-basic");
  EXPECT_EQ(r.mapping_b, "surprise-magenta");
  ASSERT_FALSE(r.changes.empty());
  EXPECT_EQ(r.changed, static_cast<int>(r.changes.size()));
  for (const GestureChange& c : r.changes) {
    EXPECT_EQ(c.clip_b, c.clip_a + "_v2");
    ASSERT_TRUE(c.stroke_delta_ms.has_value());
    EXPECT_NEAR(*c.stroke_delta_ms, 0.0, 1.0) << "the motion is the same, only the eyes differ";
  }
  const nlohmann::json doc = nlohmann::json::parse(ReadFile(dir + "/ab/changes.json"));
  EXPECT_EQ(doc["changed"], r.changed);
  const std::string md = ReadFile(dir + "/ab/changes.md");
  EXPECT_NE(md.find("| " + r.changes[0].word + " |"), std::string::npos) << md;
  EXPECT_NE(md.find(r.changes[0].clip_b), std::string::npos);
  const render::VideoInfo video = render::ProbeVideo(dir + "/ab/side_by_side.mp4");
  EXPECT_EQ(video.width, 320);
  EXPECT_EQ(video.height, 120);
  EXPECT_TRUE(video.has_audio);
  EXPECT_TRUE(fs::exists(dir + "/ab/A/timing.json"));
  EXPECT_TRUE(fs::exists(dir + "/ab/B/timing.json"));
}

// B without the "beats" section: the beat figures of both sides say what the beat layer did.
TEST(CompareTest, TheBeatLayerOfEachSideIsReported) {
  const std::string dir = testing::TempDir("mapping");
  fs::copy(DataPath("animations"), dir + "/animations", fs::copy_options::recursive);
  nlohmann::json index = nlohmann::json::parse(ReadFile(dir + "/animations/library.json"));
  index.erase("beats");
  WriteFileAtomic(dir + "/animations/library.json", index.dump(2));
  pipeline::RenderJob job = SmallJob();
  job.video = false;
  job.text = "I think we should talk about the budget before the meeting starts tomorrow morning.";
  job.emotion = Emotion::kAnger;
  const ComparisonResult r = CompareMappings(job, dir + "/animations/library.json", dir + "/ab");
  ASSERT_TRUE(r.summary_a.sync && r.summary_a.sync->beats);
  EXPECT_GT(*r.summary_a.sync->beats, 0);
  EXPECT_EQ(*r.summary_b.sync->beats, 0);
  const nlohmann::json doc = nlohmann::json::parse(ReadFile(dir + "/ab/changes.json"));
  EXPECT_EQ(doc["beats"]["a"]["beats"], *r.summary_a.sync->beats);
  EXPECT_EQ(doc["beats"]["b"]["beats"], 0);
  const std::string md = ReadFile(dir + "/ab/changes.md");
  EXPECT_NE(md.find("Beat layer: A " + std::to_string(*r.summary_a.sync->beats) + " beats ("), std::string::npos) << md;
  EXPECT_NE(md.find("; B 0 beats (0.00/s)"), std::string::npos) << md;
}

// Each side's remaps under the render's emotion: where they played, or that they did not.
TEST(CompareTest, ChangesListTheRemappedClipsOfEitherSide) {
  ComparisonResult r;
  r.mapping_a = "haru-basic";
  r.mapping_b = "joy-mid-high";
  GestureChange boat;
  boat.word_index = 7;
  boat.word = "boat";
  boat.clip_b = "joy_high";
  r.changes = {boat};
  animation::ClipRemap remap{"joy_high", "joy", "high", Emotion::kJoy, "mid", "clips.joy.mid[0]"};
  r.remaps_b = {{remap, {7}}};
  std::string md = ChangesToMarkdown(r);
  EXPECT_NE(
      md.find("\nRemapped clips (listed under another emotion or bin than their metadata names):\n\n"
              "- B: joy_high (authored for joy/high) as joy/mid (clips.joy.mid[0]): played on \"boat\" (word 7)\n"),
      std::string::npos)
      << md;
  r.remaps_a = {{remap, {}}};
  md = ChangesToMarkdown(r);
  EXPECT_NE(md.find("- A: joy_high (authored for joy/high) as joy/mid (clips.joy.mid[0]): not played\n- B: "),
            std::string::npos)
      << md;
  r.remaps_a.clear();
  r.remaps_b.clear();
  EXPECT_EQ(ChangesToMarkdown(r).find("Remapped"), std::string::npos) << "no remap, no list";
}

}  // namespace
}  // namespace gesture::mapping
