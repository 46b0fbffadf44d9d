#include "pipeline/lag_calibration.h"

#include <gtest/gtest.h>

#include "schedule/export.h"
#include "schedule/timeline.h"

namespace gesture::pipeline {
namespace {

const std::string kRoot = GESTURE_SOURCE_ROOT;

struct Fixture {
  sim::SimModel model = sim::SimModel::Load(kRoot + "/robots/haru/scene.xml");
  animation::Library library = animation::LoadLibrary(kRoot + "/animations/library.json",
                                                      animation::LoadRobotLimits(kRoot + "/robots/haru/haru.urdf"));
};

TEST(LagCalibrationTest, JobClipsAreTheEmotionsBinsAndTheMarkedClips) {
  const Fixture f;
  const std::vector<animation::ClipPtr> joy = JobClips(f.library, Emotion::kJoy, {});
  for (const animation::IntensityBin& bin : f.library.bins()) {
    for (const animation::ClipPtr& clip : f.library.ClipsFor(Emotion::kJoy, bin.name)) {
      EXPECT_NE(std::find(joy.begin(), joy.end(), clip), joy.end()) << clip->name();
    }
  }
  EXPECT_EQ(std::find(joy.begin(), joy.end(), f.library.idle()), joy.end());
  EXPECT_LT(joy.size(), f.library.all_clips().size() - 1) << "only a part of the library";
  // A force mark naming another emotion's clip adds that clip.
  const animation::ClipPtr& anger = f.library.ClipsFor(Emotion::kAnger, f.library.bins().front().name).front();
  text::WordOverride mark{
      .word_index = 1, .word = "huge", .action = text::GestureAction::kForce, .clip = anger->name()};
  const std::vector<animation::ClipPtr> marked = JobClips(f.library, Emotion::kJoy, {mark});
  EXPECT_EQ(marked.size(), joy.size() + 1);
  EXPECT_NE(std::find(marked.begin(), marked.end(), anger), marked.end());
}

// Every lag is the one the whole library's calibration measures, on one thread or two, and the timeline built
// from the job's lags is the one built from the whole library's, byte for byte.
TEST(LagCalibrationTest, SameLagsAndSameTimelineAsTheWholeLibrary) {
  const Fixture f;
  const std::map<std::string, double> all = check::CalibrateStrokeLag(f.model, f.library);
  const std::map<std::string, double> one = CalibrateJobClips(f.model, f.library, Emotion::kJoy, {}, {.threads = 1});
  const std::map<std::string, double> two = CalibrateJobClips(f.model, f.library, Emotion::kJoy, {}, {.threads = 2});
  EXPECT_EQ(one, two);
  ASSERT_FALSE(one.empty());
  for (const auto& [name, lag] : one) EXPECT_EQ(lag, all.at(name)) << name;

  const std::vector<std::string> text = {"We",  "climbed", "a",    "huge", "mountain",
                                         "and", "the",     "view", "was",  "wonderful"};
  std::vector<WordTiming> words;
  std::vector<WordPrediction> predictions;
  for (size_t i = 0; i < text.size(); ++i) {
    const double start = 120.0 + 260.0 * static_cast<double>(i);
    words.push_back({.text = text[i], .start_ms = start, .end_ms = start + 240.0});
    const double intensity = 0.15 + 0.08 * static_cast<double>((i * 7) % 11);
    predictions.push_back(
        {.word = text[i], .word_index = static_cast<int>(i), .placement = i % 3 != 2, .intensity = intensity});
  }
  schedule::ScheduleParams params;
  params.audio_end_ms = words.back().end_ms + 600.0;
  params.stroke_lag_ms = all;
  const std::string whole =
      schedule::TimelineToJsonText(schedule::BuildTimeline(predictions, words, Emotion::kJoy, f.library, params));
  params.stroke_lag_ms = one;
  const schedule::Timeline job = schedule::BuildTimeline(predictions, words, Emotion::kJoy, f.library, params);
  ASSERT_GE(job.gestures().size(), 2u);
  EXPECT_EQ(schedule::TimelineToJsonText(job), whole);
}

}  // namespace
}  // namespace gesture::pipeline
