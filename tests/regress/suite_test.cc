// The regression manifest: parsing and its errors, and the shipped suite's goldens covering every clip.
#include "regress/suite.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <set>

#include "core/error.h"
#include "core/file_util.h"
#include "regress/regress.h"
#include "report/timing_report.h"
#include "support/temp_dir.h"

namespace gesture::regress {
namespace {

namespace fs = std::filesystem;
const std::string kShippedSuite = std::string(GESTURE_SOURCE_ROOT) + "/renders/regression";

std::string Write(const std::string& manifest) {
  const std::string dir = gesture::testing::TempDir("regress");
  gesture::testing::WriteBytes(dir + "/suite.json", manifest);
  gesture::testing::WriteBytes(dir + "/take.TextGrid", "x");
  return dir;
}

TEST(SuiteTest, ReadsRenderSettingsAndCases) {
  const Suite s = LoadSuite(Write(R"({"format": "gesture-regression-suite/1",
    "render": {"model": "baseline", "size": "320x240", "quality": "review", "fps": 25},
    "tolerance_ms": 10, "frames": {"pixel_threshold": 8, "max_fraction_over": 0.05},
    "cases": [{"id": "a", "emotion": "joy", "text": "Hi there.", "intensity": [0.2, 0.9]},
              {"id": "b", "emotion": "happiness", "timings": "take.TextGrid", "intensity": 0.5, "beats": false}]})"));
  EXPECT_EQ(s.render.params.width, 320);
  EXPECT_EQ(s.render.params.height, 240);
  EXPECT_EQ(s.render.params.quality, render::Quality::kReview);
  EXPECT_DOUBLE_EQ(s.render.fps, 25.0);
  ASSERT_TRUE(s.tolerance_ms.has_value());
  EXPECT_DOUBLE_EQ(*s.tolerance_ms, 10.0);
  EXPECT_EQ(s.frames.pixel_threshold, 8);
  ASSERT_EQ(s.cases.size(), 2u);
  EXPECT_EQ(s.cases[0].intensity, (std::vector<double>{0.2, 0.9}));
  EXPECT_EQ(s.cases[1].emotion, Emotion::kJoy);
  EXPECT_EQ(s.cases[1].intensity, std::vector<double>{0.5});
  EXPECT_EQ(s.cases[1].timings_path, s.dir + "/take.TextGrid");
  EXPECT_EQ(s.GoldenDir(s.cases[0]), s.dir + "/a");
  EXPECT_TRUE(s.cases[0].beats);
  EXPECT_FALSE(s.cases[1].beats);
  // The case's settings reach its render job.
  const RegressParams params{.suite_dir = s.dir, .mapping = "lib.json", .output_dir = "run"};
  const pipeline::RenderJob a = CaseJob(s, s.cases[0], params);
  EXPECT_TRUE(a.beats);
  EXPECT_EQ(a.text, "Hi there.");
  EXPECT_EQ(a.model, "baseline");
  EXPECT_EQ(a.mapping, "lib.json");
  EXPECT_EQ(a.render.width, 320);
  EXPECT_EQ(a.fps, 25.0);
  EXPECT_TRUE(a.video);
  EXPECT_EQ(a.output_dir, "run/a");
  const pipeline::RenderJob b = CaseJob(s, s.cases[1], params);
  EXPECT_FALSE(b.beats);
  EXPECT_EQ(b.emotion, Emotion::kJoy);
  EXPECT_EQ(b.timings_path, s.dir + "/take.TextGrid");
}

std::string ErrorOf(const std::string& cases) {
  const std::string dir = Write(R"({"format": "gesture-regression-suite/1", "cases": )" + cases + "}");
  try {
    LoadSuite(dir);
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "regress.manifest");
    EXPECT_EQ(e.where().file, dir + "/suite.json");
    return e.where().field + ": " + e.message();
  }
  return "(no error)";
}

TEST(SuiteTest, BadManifestsNameTheField) {
  EXPECT_EQ(ErrorOf(R"([{"emotion": "joy", "text": "x"}])"), "cases[0].id: required field is missing");
  EXPECT_EQ(ErrorOf(R"([{"id": "A b", "emotion": "joy", "text": "x"}])"),
            "cases[0].id: expected lowercase letters, digits, '_' or '-'");
  EXPECT_EQ(ErrorOf(R"([{"id": "a", "emotion": "joy", "text": "x"}, {"id": "a", "emotion": "joy", "text": "y"}])"),
            "cases[1].id: duplicate case id 'a'");
  EXPECT_EQ(ErrorOf(R"([{"id": "a", "emotion": "joy"}])"), "cases[0].text: a case needs \"text\" or \"timings\"");
  EXPECT_EQ(ErrorOf(R"([{"id": "a", "emotion": "joy", "text": "x", "intensity": [0.2, 1.5]}])"),
            "cases[0].intensity[1]: expected a number in [0, 1]");
  EXPECT_EQ(ErrorOf(R"([{"id": "a", "emotion": "joy", "text": "x", "speed": 2}])"), "cases[0].speed: unknown field");
  EXPECT_EQ(ErrorOf(R"([{"id": "a", "emotion": "joy", "text": "x", "beats": "no"}])"),
            "cases[0].beats: expected true or false, got string");
  EXPECT_EQ(
      ErrorOf(
          R"([{"id": "a", "emotion": "joy", "text": "x"}, {"id": "b", "emotion": "joy", "text": "x", "beats": 0}])"),
      "cases[1].beats: expected true or false, got number");
  EXPECT_NE(ErrorOf(R"([{"id": "a", "emotion": "glee", "text": "x"}])").find("cases[0].emotion: "), std::string::npos);
  EXPECT_NE(ErrorOf(R"([{"id": "a", "emotion": "joy", "timings": "missing.TextGrid"}])")
                .find("cases[0].timings: no such file: "),
            std::string::npos);
  EXPECT_EQ(ErrorOf("[]"), "cases: expected a non-empty array of cases");
}

TEST(SuiteTest, StrokeFrameNamesAreSafeFileNames) {
  EXPECT_EQ(StrokeFrameName(3, "Don't"), "w003_dont.png");
  EXPECT_EQ(StrokeFrameName(41, "café"), "w041_caf.png");
}

// The shipped suite's goldens together play every clip of the shipped library at least once, include an
// imported TextGrid and a long utterance, and use the baseline predictor.
TEST(SuiteTest, ShippedGoldensCoverEveryClip) {
  const Suite suite = LoadSuite(kShippedSuite);
  EXPECT_EQ(suite.render.model, "baseline");
  std::set<std::string> library_clips;
  const std::string animations = std::string(GESTURE_SOURCE_ROOT) + "/animations/";
  const auto library = nlohmann::json::parse(ReadFile(animations + "library.json"));
  for (const auto& [emotion, bins] : library["clips"].items()) {
    for (const auto& [bin, files] : bins.items()) {
      for (const auto& file : files) {
        library_clips.insert(nlohmann::json::parse(ReadFile(animations + file.get<std::string>()))["name"]);
      }
    }
  }
  ASSERT_EQ(library_clips.size(), 48u);  // 8 emotions x 3 bins x 2 variants
  std::set<std::string> played;
  bool textgrid = false, long_utterance = false;
  for (const SuiteCase& c : suite.cases) {
    const report::TimingReport golden = report::ReadTimingReport(suite.GoldenDir(c) + "/timing.json");
    // Every case plays something: iconic gestures, or (the beat-layer cases) beats.
    EXPECT_TRUE(!golden.gestures.empty() || (golden.beats && !golden.beats->empty())) << c.id;
    for (const auto& measured : golden.gestures) {
      const report::PlannedStroke& g = measured.planned;
      played.insert(g.clip);
      EXPECT_TRUE(fs::exists(suite.GoldenDir(c) + "/frames/" + StrokeFrameName(g.word_index, g.word)))
          << c.id << " " << g.word;
    }
    textgrid |= c.timings_path.ends_with(".TextGrid");
    int words = 0;
    bool in_word = false;
    for (char ch : c.text) {
      const bool letter = std::isalpha(static_cast<unsigned char>(ch));
      words += letter && !in_word;
      in_word = letter;
    }
    long_utterance |= words >= 30;
  }
  for (const std::string& clip : library_clips) EXPECT_TRUE(played.count(clip)) << "no golden plays " << clip;
  EXPECT_TRUE(textgrid);
  EXPECT_TRUE(long_utterance);
}

}  // namespace
}  // namespace gesture::regress
