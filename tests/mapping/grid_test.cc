// The mapping grid, end to end on the shipped robot: cells, the labelled sheet, the tiled video, and a user's
// mapping that adds a bin and a clip variant.
#include "mapping/grid.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "animation/library.h"
#include "core/file_util.h"
#include "core/paths.h"
#include "image/image.h"
#include "render/video_writer.h"
#include "support/temp_dir.h"

namespace gesture::mapping {
namespace {

namespace fs = std::filesystem;

const char* kText = "Yesterday the huge wave crashed on the tiny boat near the harbour.";

pipeline::RenderJob SmallJob() {
  pipeline::RenderJob job;
  job.text = kText;
  job.model = "baseline";
  job.render.width = 160;
  job.render.height = 120;
  job.render.quality = render::Quality::kDraft;
  job.progress = false;
  return job;
}

TEST(GridTest, EveryCellPlaysTheMappingsClipForItsEmotionAndBin) {
  const std::string out = testing::TempDir("mapping");
  const GridResult grid = RenderGrid(SmallJob(), {.emotions = {Emotion::kJoy, Emotion::kSadness}, .output_dir = out});
  const animation::Library library = animation::LoadLibrary(
      DataPath("animations/library.json"), animation::LoadRobotLimits(DataPath("robots/haru/haru.urdf")));
  ASSERT_EQ(grid.bins, (std::vector<std::string>{"low", "mid", "high"}));
  ASSERT_EQ(grid.cells.size(), 6u);
  for (const GridCell& cell : grid.cells) {
    const auto& clips = library.ClipsFor(cell.emotion, cell.bin);
    EXPECT_EQ(cell.clip, clips[static_cast<size_t>(grid.word_index) % clips.size()]->name());
    EXPECT_TRUE(cell.summary.pass) << cell.folder;
    EXPECT_EQ(cell.summary.gestures, 1) << cell.folder;
    EXPECT_TRUE(fs::exists(fs::path(out) / cell.folder / "timing.json"));
  }
  EXPECT_TRUE(grid.all_pass);

  const nlohmann::json doc = nlohmann::json::parse(ReadFile(out + "/grid.json"));
  EXPECT_EQ(doc["format"], "gesture-grid/1");
  EXPECT_EQ(doc["cells"].size(), 6u);
  EXPECT_EQ(doc["cells"][0]["emotion"], "joy");
  EXPECT_EQ(doc["cells"][3]["emotion"], "sadness");

  // The sheet: 3 columns of 160 x 120 frames plus labels; frames differ between bins (different clips).
  const image::Image sheet = image::ReadPng(out + "/contact_sheet.png");
  EXPECT_GT(sheet.width, 3 * 160);
  EXPECT_GT(sheet.height, 2 * 120);
  const render::VideoInfo video = render::ProbeVideo(out + "/grid.mp4");
  EXPECT_EQ(video.width, 3 * 160);
  EXPECT_EQ(video.height, 2 * 120);
  EXPECT_TRUE(video.has_audio);
  EXPECT_GT(video.duration_s, 1.5);
}

TEST(GridTest, AUsersMappingWithAnExtraBinAndVariantsGetsAColumnPerBin) {
  const std::string dir = testing::TempDir("mapping");
  fs::copy(DataPath("animations"), dir + "/animations", fs::copy_options::recursive);
  nlohmann::json index = nlohmann::json::parse(ReadFile(dir + "/animations/library.json"));
  index["bins"] = {{{"name", "low"}, {"min", 0.0}, {"max", 0.3}},
                   {{"name", "mid"}, {"min", 0.3}, {"max", 0.55}},
                   {{"name", "high"}, {"min", 0.55}, {"max", 0.8}},
                   {{"name", "peak"}, {"min", 0.8}, {"max", 1.0}}};
  // Two variants in the new bin: copies of the high and mid clips, declared as "peak".
  for (auto& [emotion, bins] : index["clips"].items()) {
    bins["peak"] = nlohmann::json::array();
    for (const std::string source : {"high", "mid"}) {
      nlohmann::json clip = nlohmann::json::parse(ReadFile(dir + "/animations/" + emotion + "_" + source + ".json"));
      const std::string name = emotion + "_peak_" + source;
      clip["name"] = name;
      clip["metadata"]["intensity_bin"] = "peak";
      WriteFileAtomic(dir + "/animations/" + name + ".json", clip.dump(2));
      bins["peak"].push_back(name + ".json");
    }
  }
  WriteFileAtomic(dir + "/animations/library.json", index.dump(2));

  pipeline::RenderJob job = SmallJob();
  job.mapping = dir + "/animations/library.json";
  job.video = false;
  const GridResult grid =
      RenderGrid(job, {.emotions = {Emotion::kAnger}, .word_index = 3, .output_dir = dir + "/grid"});
  ASSERT_EQ(grid.bins.size(), 4u);
  ASSERT_EQ(grid.cells.size(), 4u);
  EXPECT_EQ(grid.word, "wave");
  // Word 3 picks variant 3 % 2 = 1 of the peak bin, and of the high bin (anger_high, anger_high_b).
  EXPECT_EQ(grid.cells[3].bin, "peak");
  EXPECT_EQ(grid.cells[3].clip, "anger_peak_mid");
  EXPECT_EQ(grid.cells[2].clip, "anger_high_b");
  EXPECT_FALSE(fs::exists(dir + "/grid/grid.mp4"));
}

TEST(GridTest, AWordPastTheEndIsAnError) {
  const std::string dir = testing::TempDir("mapping");
  pipeline::RenderJob job = SmallJob();
  job.video = false;
  try {
    RenderGrid(job, {.emotions = {Emotion::kJoy}, .word_index = 99, .output_dir = dir});
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "grid.params");
    EXPECT_NE(std::string(e.what()).find("12 words"), std::string::npos) << e.what();
    EXPECT_EQ(e.where().field, "word_index");
  }
}

}  // namespace
}  // namespace gesture::mapping
