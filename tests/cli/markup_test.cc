// Gesture marks in the text (docs/markup.md) through the real CLI: speak, predict and render take marked-up text,
// the marks produce no words and no sound, and words.json / prediction.json / timeline.json agree word for word.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>

#include "core/file_util.h"
#include "core/subprocess.h"
#include "support/gesture_cli.h"
#include "support/temp_dir.h"

namespace gesture {
namespace {

using testing::Gesture;

const std::string kPlain = "The huge wave crashed on the tiny boat.";
const std::string kMarked =
    "The <mark name=\"gesture:none\"/>huge wave crashed on the <mark name=\"gesture:force clip=joy_high\"/>tiny "
    "<mark name=\"gesture:lead=-40\"/>boat.";

nlohmann::json ReadJson(const std::string& path) { return nlohmann::json::parse(ReadFile(path)); }

TEST(MarkupCommandTest, SpeakGivesTheTimingsOfThePlainText) {
  const std::string dir = testing::TempDir("cli_markup");
  const ProcessResult plain = Gesture({"speak", "--text", kPlain, "-o", dir + "/plain"});
  ASSERT_EQ(plain.exit_code, 0) << plain.output;
  const ProcessResult marked = Gesture({"speak", "--text", kMarked, "-o", dir + "/marked"});
  ASSERT_EQ(marked.exit_code, 0) << marked.output;
  EXPECT_NE(marked.output.find("3 gesture marks removed before synthesis"), std::string::npos) << marked.output;
  const nlohmann::json a = ReadJson(dir + "/plain/words.json");
  const nlohmann::json b = ReadJson(dir + "/marked/words.json");
  EXPECT_EQ(b["text"], kPlain);
  EXPECT_EQ(a["words"], b["words"]) << "the same words, offsets and timings, to the last digit";
  EXPECT_EQ(a["duration_ms"], b["duration_ms"]);
  EXPECT_EQ(ReadFile(dir + "/plain/speech.wav"), ReadFile(dir + "/marked/speech.wav"));
  // Imported timings (which carry no marks) checked against a marked-up text: matched on its plain words.
  const ProcessResult imported =
      Gesture({"speak", "--timings", dir + "/plain/words.json", "--text", kMarked, "-o", dir + "/imported"});
  ASSERT_EQ(imported.exit_code, 0) << imported.output;
  const nlohmann::json c = ReadJson(dir + "/imported/words.json");
  EXPECT_EQ(c["text"], kPlain);
  EXPECT_EQ(a["words"], c["words"]);
}

TEST(MarkupCommandTest, PredictRecordsTheOverridesOnTheWordsOfThePlainText) {
  const ProcessResult run = Gesture({"predict", "--baseline", "--json", "--emotion", "surprise", "--text", kMarked});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const nlohmann::json j = nlohmann::json::parse(run.output);
  EXPECT_EQ(j["text"], kPlain);
  const nlohmann::json& words = j["words"];
  ASSERT_EQ(words.size(), 8u);
  EXPECT_EQ(words[1]["word"], "huge");
  EXPECT_EQ(words[1]["override"], "none");
  EXPECT_FALSE(words[1]["placement"].get<bool>()) << "the baseline places 'huge'; the mark suppresses it";
  EXPECT_GT(words[1]["placement_probability"].get<double>(), 0.5) << "the model's own probability is kept";
  EXPECT_EQ(words[6]["word"], "tiny");
  EXPECT_EQ(words[6]["override"], "force");
  EXPECT_EQ(words[6]["override_clip"], "joy_high");
  EXPECT_TRUE(words[6]["placement"].get<bool>());
  EXPECT_DOUBLE_EQ(words[6]["intensity"].get<double>(), 0.85);  // joy_high is listed under "high", [0.7, 1]
  EXPECT_EQ(words[7]["override"], "lead");
  EXPECT_EQ(words[7]["override_lead_ms"], -40);
  for (size_t i : {0u, 2u, 3u, 4u, 5u}) EXPECT_FALSE(words[i].contains("override")) << i;
}

TEST(MarkupCommandTest, RenderKeepsWordsPredictionAndTimelineAligned) {
  const std::string dir = testing::TempDir("cli_markup");
  const ProcessResult run =
      Gesture({"render", "--text", kMarked, "--emotion", "surprise", "--model", "baseline", "--no-video", "-o", dir});
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("[markup] 3 marked words"), std::string::npos) << run.output;
  const nlohmann::json words = ReadJson(dir + "/words.json");
  const nlohmann::json prediction = ReadJson(dir + "/prediction.json");
  const nlohmann::json timeline = ReadJson(dir + "/timeline.json");
  EXPECT_EQ(words["text"], kPlain);
  EXPECT_EQ(prediction["text"], kPlain);
  ASSERT_EQ(words["words"].size(), 8u);
  ASSERT_EQ(prediction["words"].size(), words["words"].size());
  ASSERT_EQ(timeline["words"].size(), words["words"].size());
  for (size_t i = 0; i < words["words"].size(); ++i) {
    const nlohmann::json& w = words["words"][i];
    const nlohmann::json& p = prediction["words"][i];
    EXPECT_EQ(p["index"], i);
    EXPECT_EQ(p["word"], w["word"]) << i;
    EXPECT_EQ(p["char_begin"], w["char_begin"]) << i;
    EXPECT_EQ(p["char_end"], w["char_end"]) << i;
    EXPECT_EQ(timeline["words"][i]["text"], w["word"]) << i;
  }
  // The forced clip plays on 'tiny' with the default lead; 'huge' (suppressed) has no gesture.
  bool tiny = false;
  for (const nlohmann::json& g : timeline["gestures"]) {
    EXPECT_NE(g["word"], "huge");
    if (g["word"] != "tiny") continue;
    tiny = true;
    EXPECT_EQ(g["word_index"], 6);
    EXPECT_EQ(g["clip"], "joy_high");
    EXPECT_DOUBLE_EQ(g["planned_stroke_ms"].get<double>(), words["words"][6]["start_ms"].get<double>() - 80.0);
  }
  EXPECT_TRUE(tiny) << timeline.dump(1);
  for (const nlohmann::json& d : timeline["dropped"]) {
    EXPECT_NE(d["word"], "tiny") << "a forced gesture is not dropped for an unforced one: " << d.dump();
  }
}

TEST(MarkupCommandTest, BadMarksFailWithTheirIdAndColumn) {
  const ProcessResult run =
      Gesture({"predict", "--baseline", "--text", "The <mark name=\"gesture:force clp=joy_high\"/>huge wave"});
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("[gesture.markup.key] --text:1:31: unknown key 'clp' in gesture mark; expected force, "
                            "none, clip=NAME, bin=NAME or lead=MS"),
            std::string::npos)
      << run.output;
  const std::string dir = testing::TempDir("cli_markup");
  const ProcessResult render = Gesture({"render", "--text", "A <mark name=\"gesture:force clip=joy_hihg\"/>wave",
                                        "--emotion", "joy", "--model", "baseline", "--no-video", "-o", dir});
  EXPECT_EQ(render.exit_code, 1);
  EXPECT_NE(render.output.find("[gesture.markup.clip] text:1:3: clip 'joy_hihg' for the word 'wave' (word 1)"),
            std::string::npos)
      << render.output;
  EXPECT_FALSE(std::filesystem::exists(dir + "/words.json")) << "nothing is written";
}

}  // namespace
}  // namespace gesture
