// Markup overrides in the scheduler and in the predictions: force, none, clip=, bin=, lead=, and the rule that a
// forced gesture wins its overlaps with unforced ones.
#include "schedule/overrides.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "schedule/timeline.h"
#include "test_library.h"

namespace gesture::schedule {
namespace {

using testing::Predictions;
using testing::ShippedLibrary;
using testing::Timings;
using testing::W;

text::WordOverride Force(int word_index, std::string word, std::string clip = "", std::string bin = "") {
  text::WordOverride o;
  o.word_index = word_index;
  o.word = std::move(word);
  o.action = text::GestureAction::kForce;
  o.clip = std::move(clip);
  o.bin = std::move(bin);
  o.source = "--text";
  o.line = 1;
  o.column = 7;
  return o;
}

text::WordOverride None(int word_index, std::string word) {
  text::WordOverride o = Force(word_index, std::move(word));
  o.action = text::GestureAction::kNone;
  return o;
}

text::WordOverride Lead(int word_index, std::string word, int lead_ms) {
  text::WordOverride o = Force(word_index, std::move(word));
  o.action = text::GestureAction::kPredicted;
  o.lead_ms = lead_ms;
  return o;
}

// Whether `clip` is one of the library's variants for (emotion, bin): how an unmarked word's clip is chosen.
bool IsVariantOf(const std::string& clip, Emotion emotion, const std::string& bin) {
  for (const auto& c : ShippedLibrary().ClipsFor(emotion, bin)) {
    if (c->name() == clip) return true;
  }
  return false;
}

Timeline Build(const std::vector<W>& words, Emotion emotion, std::vector<text::WordOverride> overrides,
               ScheduleParams params = {.audio_end_ms = 8000}) {
  params.overrides = std::move(overrides);
  return BuildTimeline(Predictions(words), Timings(words), emotion, ShippedLibrary(), params);
}

const std::vector<W> kWords = {{"the", 500, 700},    {"huge", 1000, 1300, true, 0.5},
                               {"wave", 1300, 1600}, {"crashed", 3000, 3400, true, 0.9},
                               {"on", 3400, 3500},   {"boat", 5000, 5400}};

TEST(OverridesTest, WithoutOverridesThePredictionDecides) {
  const Timeline tl = Build(kWords, Emotion::kJoy, {});
  ASSERT_EQ(tl.gestures().size(), 2u);
  EXPECT_EQ(tl.gestures()[0].word, "huge");
  EXPECT_EQ(tl.gestures()[1].word, "crashed");
}

TEST(OverridesTest, ForcePlacesAnUnpredictedWordWithItsPredictedIntensity) {
  std::vector<W> words = kWords;
  words[5].intensity = 0.55;  // "boat": not placed by the prediction
  const Timeline tl = Build(words, Emotion::kJoy, {Force(5, "boat")});
  ASSERT_EQ(tl.gestures().size(), 3u);
  const ScheduledGesture& boat = tl.gestures()[2];
  EXPECT_EQ(boat.word, "boat");
  EXPECT_DOUBLE_EQ(boat.intensity, 0.55);
  EXPECT_EQ(boat.bin, "mid");
  EXPECT_TRUE(IsVariantOf(boat.clip, Emotion::kJoy, "mid")) << boat.clip;
  EXPECT_DOUBLE_EQ(boat.planned_stroke_ms, 5000.0 - 80.0);
}

TEST(OverridesTest, ForceWithABinTakesTheBinsCentreAndItsClips) {
  const Timeline tl = Build(kWords, Emotion::kSadness, {Force(5, "boat", "", "high"), Force(1, "huge", "", "low")});
  ASSERT_EQ(tl.gestures().size(), 3u);
  EXPECT_EQ(tl.gestures()[0].word, "huge");
  EXPECT_EQ(tl.gestures()[0].bin, "low");
  EXPECT_DOUBLE_EQ(tl.gestures()[0].intensity, 0.2);  // low is [0, 0.4)
  EXPECT_TRUE(IsVariantOf(tl.gestures()[0].clip, Emotion::kSadness, "low")) << tl.gestures()[0].clip;
  EXPECT_EQ(tl.gestures()[2].bin, "high");
  EXPECT_DOUBLE_EQ(tl.gestures()[2].intensity, 0.85);  // high is [0.7, 1]
  EXPECT_TRUE(IsVariantOf(tl.gestures()[2].clip, Emotion::kSadness, "high")) << tl.gestures()[2].clip;
}

TEST(OverridesTest, ForceWithAClipPlaysThatClipEvenFromAnotherEmotion) {
  const Timeline tl = Build(kWords, Emotion::kSadness, {Force(5, "boat", "joy_high")});
  ASSERT_EQ(tl.gestures().size(), 3u);
  const ScheduledGesture& boat = tl.gestures()[2];
  EXPECT_EQ(boat.clip, "joy_high");
  EXPECT_EQ(boat.clip_ptr->name(), "joy_high");
  EXPECT_EQ(boat.bin, "high");  // the bin that lists joy_high
  EXPECT_DOUBLE_EQ(boat.intensity, 0.85);
  EXPECT_DOUBLE_EQ(boat.start_ms + boat.clip_ptr->sync().stroke * 1000.0, 5000.0 - 80.0);
  // clip= and bin= together: the clip plays, the bin gives the intensity
  const Timeline both = Build(kWords, Emotion::kSadness, {Force(5, "boat", "joy_high", "low")});
  EXPECT_EQ(both.gestures()[2].clip, "joy_high");
  EXPECT_EQ(both.gestures()[2].bin, "low");
  EXPECT_DOUBLE_EQ(both.gestures()[2].intensity, 0.2);
}

TEST(OverridesTest, NoneSuppressesAPredictedGesture) {
  const Timeline tl = Build(kWords, Emotion::kJoy, {None(3, "crashed")});
  ASSERT_EQ(tl.gestures().size(), 1u);
  EXPECT_EQ(tl.gestures()[0].word, "huge");
  EXPECT_TRUE(tl.dropped().empty()) << "a suppressed word is not a dropped gesture";
}

TEST(OverridesTest, LeadMovesOnlyThatWordsStroke) {
  const Timeline tl = Build(kWords, Emotion::kJoy, {Lead(3, "crashed", -40), Lead(5, "boat", -150)});
  ASSERT_EQ(tl.gestures().size(), 2u) << "lead= alone does not place 'boat'";
  EXPECT_DOUBLE_EQ(tl.gestures()[0].planned_stroke_ms, 1000.0 - 80.0);
  EXPECT_DOUBLE_EQ(tl.gestures()[1].planned_stroke_ms, 3000.0 - 40.0);
  const ScheduledGesture& g = tl.gestures()[1];
  EXPECT_DOUBLE_EQ(g.start_ms + g.clip_ptr->sync().stroke * 1000.0, 2960.0);
  // force and lead together
  text::WordOverride forced_lead = Force(5, "boat");
  forced_lead.lead_ms = 0;
  const Timeline both = Build(kWords, Emotion::kJoy, {forced_lead});
  ASSERT_EQ(both.gestures().size(), 3u);
  EXPECT_DOUBLE_EQ(both.gestures()[2].planned_stroke_ms, 5000.0);
}

// joy_mid: stroke 0.471 s, relax 0.941 s; "happy" at 1300 starts before the relax point of "so" at 1000.
TEST(OverridesTest, AForcedGestureWinsAnOverlapWithAStrongerUnforcedOne) {
  const std::vector<W> words = {{"so", 1000, 1200, true, 0.9}, {"happy", 1300, 1600, true, 0.5}};
  const Timeline plain = Build(words, Emotion::kJoy, {}, {.audio_end_ms = 4000, .coarticulate = false});
  ASSERT_EQ(plain.gestures().size(), 1u);
  EXPECT_EQ(plain.gestures()[0].word, "so") << "without the mark the stronger gesture stays";

  for (bool coarticulate : {false, true}) {
    const Timeline tl =
        Build(words, Emotion::kJoy, {Force(1, "happy")}, {.audio_end_ms = 4000, .coarticulate = coarticulate});
    // Co-articulation may keep both; whatever is dropped, it is never the forced gesture.
    bool happy_kept = false;
    for (const auto& g : tl.gestures()) happy_kept |= g.word == "happy";
    EXPECT_TRUE(happy_kept) << coarticulate;
    for (const auto& g : tl.gestures())
      if (g.word == "happy") EXPECT_DOUBLE_EQ(g.intensity, 0.5);
    if (!coarticulate || tl.gestures().size() == 1) {
      ASSERT_EQ(tl.gestures().size(), 1u) << coarticulate;
      ASSERT_EQ(tl.dropped().size(), 1u);
      EXPECT_EQ(tl.dropped()[0].word, "so");
      EXPECT_EQ(tl.dropped()[0].reason_id, coarticulate ? kDropUnreachable : kDropOverlap);
      EXPECT_NE(tl.dropped()[0].reason.find("a 'force' mark puts on 'happy'"), std::string::npos)
          << tl.dropped()[0].reason;
    }
  }
  // The same when the forced gesture is the earlier one.
  const Timeline early = Build({{"so", 1000, 1200, true, 0.2}, {"happy", 1300, 1600, true, 0.9}}, Emotion::kJoy,
                               {Force(0, "so")}, {.audio_end_ms = 4000, .coarticulate = false});
  ASSERT_EQ(early.gestures().size(), 1u);
  EXPECT_EQ(early.gestures()[0].word, "so");
  // Two forced gestures: the usual overlap rule decides between them.
  const Timeline two =
      Build(words, Emotion::kJoy, {Force(0, "so"), Force(1, "happy")}, {.audio_end_ms = 4000, .coarticulate = false});
  ASSERT_EQ(two.gestures().size(), 1u);
  EXPECT_EQ(two.gestures()[0].word, "so");
}

TEST(OverridesTest, UnknownClipsAndBinsNameTheMark) {
  try {
    Build(kWords, Emotion::kJoy, {Force(5, "boat", "joy_hihg")});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "markup.clip");
    EXPECT_EQ(e.where().column, 7);
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("[gesture.markup.clip] --text:1:7: clip 'joy_hihg' for the word 'boat' (word 5) is not a "
                         "gesture clip of the library ",
                         0),
              0u)
        << what;
    EXPECT_NE(what.find("; expected one of: "), std::string::npos) << what;
    EXPECT_NE(what.find("joy_high"), std::string::npos) << what;
    EXPECT_EQ(what.find("idle"), std::string::npos) << "the idle clip is not a gesture: " << what;
  }
  try {
    Build(kWords, Emotion::kJoy, {Force(5, "boat", "", "huge")});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "markup.bin");
    EXPECT_NE(std::string(e.what()).find("expected one of: low, mid, high"), std::string::npos) << e.what();
  }
  try {
    Build(kWords, Emotion::kJoy, {Force(6, "past")});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "schedule.params");
    EXPECT_EQ(e.where().field, "overrides[0]");
  }
}

TEST(OverridesTest, ApplyOverridesChangesPlacementAndIntensityOnly) {
  const std::vector<WordPrediction> predictions = Predictions(kWords);
  const std::vector<WordPrediction> out =
      ApplyOverrides(predictions, {Force(5, "boat", "", "high"), None(3, "crashed"), Lead(1, "huge", -40)},
                     Emotion::kJoy, ShippedLibrary());
  ASSERT_EQ(out.size(), predictions.size());
  EXPECT_TRUE(out[5].placement);
  EXPECT_DOUBLE_EQ(out[5].intensity, 0.85);
  EXPECT_DOUBLE_EQ(out[5].placement_probability, predictions[5].placement_probability);
  EXPECT_FALSE(out[3].placement);
  EXPECT_DOUBLE_EQ(out[3].intensity, predictions[3].intensity);
  EXPECT_TRUE(out[1].placement);
  EXPECT_DOUBLE_EQ(out[1].intensity, 0.5);
  for (size_t i : {0u, 2u, 4u}) EXPECT_EQ(out[i].placement, predictions[i].placement) << i;
}

}  // namespace
}  // namespace gesture::schedule
