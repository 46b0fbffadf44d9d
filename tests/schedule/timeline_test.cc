#include "schedule/timeline.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>

#include "core/error.h"
#include "core/file_util.h"
#include "test_library.h"

namespace gesture::schedule {
namespace {

using testing::Predictions;
using testing::ShippedLibrary;
using testing::Timings;
using testing::W;

Timeline Build(const std::vector<W>& words, Emotion emotion, ScheduleParams params = {}) {
  return BuildTimeline(Predictions(words), Timings(words), emotion, ShippedLibrary(), params);
}

int JointIndex(const Timeline& tl, const std::string& name) {
  for (size_t i = 0; i < tl.joint_names().size(); ++i)
    if (tl.joint_names()[i] == name) return static_cast<int>(i);
  return -1;
}

TEST(TimelineTest, StrokeLandsAtOnsetPlusLeadExactly) {
  const std::vector<W> words = {{"we", 500, 700},
                                {"won", 1000, 1300, true, 0.9},
                                {"the", 1300, 1500},
                                {"cup", 3000, 3300, true, 0.5},
                                {"today", 5000, 5400, true, 0.2}};
  for (double lead : {-160.0, -80.0, -40.0, 0.0}) {
    Timeline tl = Build(words, Emotion::kJoy, {.lead_ms = lead, .audio_end_ms = 7000});
    ASSERT_EQ(tl.gestures().size(), 3u) << lead;
    EXPECT_TRUE(tl.dropped().empty());
    for (const auto& g : tl.gestures()) {
      EXPECT_DOUBLE_EQ(g.planned_stroke_ms, g.word_onset_ms + lead) << g.word;
      EXPECT_DOUBLE_EQ(g.start_ms + g.clip_ptr->sync().stroke * 1000.0, g.planned_stroke_ms) << g.word;
      EXPECT_EQ(g.adjustment, "");
    }
  }
}

TEST(TimelineTest, StrokeLagStartsTheClipEarlierAndKeepsThePlannedStroke) {
  const std::vector<W> words = {{"we", 500, 700}, {"won", 1000, 1300, true, 0.9}, {"cup", 3000, 3300, true, 0.5}};
  ScheduleParams params{.lead_ms = -80.0, .audio_end_ms = 7000};
  params.stroke_lag_ms = {{"joy_high", 82.0}, {"joy_high_b", 82.0}};  // joy_mid* not calibrated: no compensation
  Timeline tl = Build(words, Emotion::kJoy, params);
  ASSERT_EQ(tl.gestures().size(), 2u);
  const ScheduledGesture& won = tl.gestures()[0];
  const ScheduledGesture& cup = tl.gestures()[1];
  EXPECT_EQ(won.clip.rfind("joy_high", 0), 0u) << won.clip;
  EXPECT_DOUBLE_EQ(won.planned_stroke_ms, 920.0);
  EXPECT_DOUBLE_EQ(won.stroke_lag_ms, 82.0);
  EXPECT_DOUBLE_EQ(won.start_ms + won.clip_ptr->sync().stroke * 1000.0, 920.0 - 82.0);
  EXPECT_DOUBLE_EQ(cup.stroke_lag_ms, 0.0);
  EXPECT_DOUBLE_EQ(cup.start_ms + cup.clip_ptr->sync().stroke * 1000.0, cup.planned_stroke_ms);
}

TEST(TimelineTest, BinsChooseTheClip) {
  Timeline tl = Build({{"a", 1000, 1200, true, 0.9},
                       {"b", 4000, 4200, true, 0.5},
                       {"c", 7000, 7200, true, 0.2},
                       {"d", 10000, 10200, true, 0.4},
                       {"e", 13000, 13200, true, 0.7}},
                      Emotion::kSadness, {.audio_end_ms = 16000});
  ASSERT_EQ(tl.gestures().size(), 5u);
  // The clip is one of the bin's variants (sadness_high, sadness_high_b, ...).
  auto variant_of = [](const ScheduledGesture& g, const std::string& base) { return g.clip.rfind(base, 0) == 0; };
  EXPECT_TRUE(variant_of(tl.gestures()[0], "sadness_high")) << tl.gestures()[0].clip;
  EXPECT_TRUE(variant_of(tl.gestures()[1], "sadness_mid")) << tl.gestures()[1].clip;
  EXPECT_TRUE(variant_of(tl.gestures()[2], "sadness_low")) << tl.gestures()[2].clip;
  EXPECT_TRUE(variant_of(tl.gestures()[3], "sadness_mid")) << tl.gestures()[3].clip;   // 0.4 starts "mid"
  EXPECT_TRUE(variant_of(tl.gestures()[4], "sadness_high")) << tl.gestures()[4].clip;  // 0.7 starts "high"
  EXPECT_EQ(tl.gestures()[0].bin, "high");
}

TEST(TimelineTest, SamplerPlaysTheClipAtItsPlacedTime) {
  Timeline tl = Build({{"won", 1000, 1300, true, 0.9}}, Emotion::kAnger, {.audio_end_ms = 4000});
  ASSERT_EQ(tl.gestures().size(), 1u);
  const auto& g = tl.gestures()[0];
  const auto& clip = *g.clip_ptr;
  const auto& idle = *ShippedLibrary().idle();
  const int pitch = JointIndex(tl, "neck_pitch");
  auto idle_pitch = [&](double t_ms) {
    return idle.tracks()[static_cast<size_t>(idle.TrackIndex("neck_pitch"))].ValueAt(
        std::fmod(t_ms / 1000.0, idle.duration_s()));
  };
  auto clip_pitch = [&](double t_ms) {
    return g.amplitude *
           clip.tracks()[static_cast<size_t>(clip.TrackIndex("neck_pitch"))].ValueAt((t_ms - g.start_ms) / 1000.0);
  };
  // Before the gesture: idle only. At its start: still the idle pose (the clip starts at home, idle fades out).
  EXPECT_NEAR(tl.Sample(0.3).positions[static_cast<size_t>(pitch)], idle_pitch(300), 1e-12);
  EXPECT_NEAR(tl.Sample(g.start_ms / 1000.0).positions[static_cast<size_t>(pitch)], idle_pitch(g.start_ms), 1e-12);
  // Once the idle has faded out (blend_ms after the start), exactly the clip.
  for (double t_ms : {g.start_ms + 150.0, g.planned_stroke_ms, g.planned_stroke_ms + 123.0})
    EXPECT_NEAR(tl.Sample(t_ms / 1000.0).positions[static_cast<size_t>(pitch)], clip_pitch(t_ms), 1e-12) << t_ms;
  // The stroke joint peaks at the planned stroke (peak displacement, the documented stroke definition).
  double best_t = 0, best = -1;
  for (double t = 0; t < 4.0; t += 0.001) {
    const double v = std::abs(tl.Sample(t).positions[static_cast<size_t>(pitch)]);
    if (v > best) best = v, best_t = t;
  }
  EXPECT_NEAR(best_t * 1000.0, g.planned_stroke_ms, 1.0);
  // Eyes take the clip's colour between ready and relax (anger: red).
  EXPECT_GT(tl.Sample(g.planned_stroke_ms / 1000.0).eyes.left.r, 0.9);
  EXPECT_LT(tl.Sample(g.planned_stroke_ms / 1000.0).eyes.left.g, 0.2);
}

TEST(TimelineTest, LeadOutsideTheTightBandIsRejected) {
  for (double lead : {-161.0, 1.0}) {
    try {
      Build({{"a", 1000, 1200, true, 0.9}}, Emotion::kJoy, {.lead_ms = lead});
      FAIL() << lead;
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "schedule.lead_out_of_band");
    }
  }
  try {
    Build({{"a", 1000, 1200, true, 0.9}}, Emotion::kJoy, {.lead_ms = -200});
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(),
                 "[gesture.schedule.lead_out_of_band] lead_ms: lead -200.0 ms is outside the tight band [-160, 0] ms "
                 "(stroke - onset)");
  }
}

// joy_high: stroke 0.4 s, relax 0.8 s, 1.2 s long; joy_mid: stroke 0.471 s, relax 0.941 s.
// Without co-articulation, the stronger of two overlapping gestures stays.
TEST(TimelineTest, OverlapLaterStrongerWins) {
  Timeline tl = Build({{"so", 1000, 1200, true, 0.5}, {"happy", 1300, 1600, true, 0.9}}, Emotion::kJoy,
                      {.audio_end_ms = 4000, .coarticulate = false});
  ASSERT_EQ(tl.gestures().size(), 1u);
  EXPECT_EQ(tl.gestures()[0].word, "happy");
  ASSERT_EQ(tl.dropped().size(), 1u);
  EXPECT_EQ(tl.dropped()[0].word, "so");
  EXPECT_EQ(tl.dropped()[0].reason_id, kDropOverlap);
  EXPECT_EQ(tl.dropped()[0].clip, "joy_mid");
}

TEST(TimelineTest, OverlapEarlierStrongerWins) {
  Timeline tl = Build({{"so", 1000, 1200, true, 0.9}, {"happy", 1300, 1600, true, 0.5}}, Emotion::kJoy,
                      {.audio_end_ms = 4000, .coarticulate = false});
  ASSERT_EQ(tl.gestures().size(), 1u);
  EXPECT_EQ(tl.gestures()[0].word, "so");
  ASSERT_EQ(tl.dropped().size(), 1u);
  EXPECT_EQ(tl.dropped()[0].word, "happy");
  EXPECT_EQ(tl.dropped()[0].reason_id, kDropOverlap);
  EXPECT_EQ(tl.dropped()[0].reason,
            "starts at 749.0 ms, before the relax point (1320.0 ms) of 'so' (intensity 90.0%), which is at least "
            "as strong");
  // equal intensity: the earlier one stays
  Timeline tie = Build({{"so", 1000, 1200, true, 0.8}, {"happy", 1300, 1600, true, 0.8}}, Emotion::kJoy,
                       {.audio_end_ms = 4000, .coarticulate = false});
  ASSERT_EQ(tie.gestures().size(), 1u);
  EXPECT_EQ(tie.gestures()[0].word, "so");
}

TEST(TimelineTest, LaterGestureAfterRelaxCutsTheEarlierWithAFade) {
  Timeline tl =
      Build({{"so", 1000, 1200, true, 0.9}, {"happy", 1900, 2200, true, 0.9}}, Emotion::kJoy, {.audio_end_ms = 4000});
  ASSERT_EQ(tl.gestures().size(), 2u);
  const auto& a = tl.gestures()[0];
  const auto& b = tl.gestures()[1];
  EXPECT_EQ(a.adjustment, kAdjustCutByNext);
  EXPECT_DOUBLE_EQ(a.fade_start_ms, b.start_ms);  // 1420 ms, after a's relax at 1320 ms
  EXPECT_DOUBLE_EQ(b.start_ms, 1420.0);
  EXPECT_GE(a.end_ms - a.fade_start_ms, 150.0 - 1e-9);
  EXPECT_LE(a.end_ms, 520.0 + 1200.0);
  EXPECT_DOUBLE_EQ(a.WeightAt(b.start_ms - 1), 1.0);
  EXPECT_DOUBLE_EQ(a.WeightAt(a.end_ms), 0.0);
  EXPECT_GT(a.WeightAt((a.fade_start_ms + a.end_ms) / 2), 0.0);
  EXPECT_DOUBLE_EQ(b.planned_stroke_ms, 1820.0);  // the later stroke is untouched
}

TEST(TimelineTest, NeverBeforeZero) {
  // joy_high needs 400 ms before its stroke. Onset 420: start -60 -> shifted to 0, stroke 400 (20 ms before the
  // onset, still tight). Onset 100: the stroke could not land before the onset -> dropped.
  Timeline shifted = Build({{"oh", 420, 600, true, 0.9}}, Emotion::kJoy, {.audio_end_ms = 3000});
  ASSERT_EQ(shifted.gestures().size(), 1u);
  EXPECT_DOUBLE_EQ(shifted.gestures()[0].start_ms, 0.0);
  EXPECT_DOUBLE_EQ(shifted.gestures()[0].planned_stroke_ms, 400.0);
  EXPECT_EQ(shifted.gestures()[0].adjustment, kAdjustShifted);
  Timeline dropped = Build({{"oh", 100, 300, true, 0.9}}, Emotion::kJoy, {.audio_end_ms = 3000, .coarticulate = false});
  EXPECT_TRUE(dropped.gestures().empty());
  ASSERT_EQ(dropped.dropped().size(), 1u);
  EXPECT_EQ(dropped.dropped()[0].reason_id, kDropBeforeStart);
  EXPECT_EQ(dropped.dropped()[0].reason,
            "clip 'joy_high' needs 400.0 ms before its stroke; starting at 0 puts the stroke 300.0 ms after the "
            "word onset (tight band ends at 0), and entering it late fails: co-articulation is off");
}

TEST(TimelineTest, SettlesHomeByTheAudioEnd) {
  Timeline tl = Build({{"end", 3000, 3200, true, 0.9}}, Emotion::kAnger, {.audio_end_ms = 3300});
  ASSERT_EQ(tl.gestures().size(), 1u);
  const auto& g = tl.gestures()[0];
  EXPECT_EQ(g.adjustment, kAdjustCutAtEnd);
  EXPECT_DOUBLE_EQ(g.end_ms, 3300.0);
  EXPECT_GE(g.fade_start_ms, g.planned_stroke_ms);
  // At the audio end only the idle layer is left.
  Timeline idle_only = Build({{"end", 3000, 3200}}, Emotion::kAnger, {.audio_end_ms = 3300});
  auto a = tl.Sample(3.3), b = idle_only.Sample(3.3);
  for (size_t j = 0; j < a.positions.size(); ++j) EXPECT_DOUBLE_EQ(a.positions[j], b.positions[j]) << j;
  // No room to stroke and settle: dropped.
  Timeline late = Build({{"end", 3000, 3050, true, 0.9}}, Emotion::kAnger, {});
  EXPECT_DOUBLE_EQ(late.audio_end_ms(), 3050.0);  // default: end of the last word
  ASSERT_EQ(late.dropped().size(), 1u);
  EXPECT_EQ(late.dropped()[0].reason_id, kDropAfterEnd);
}

TEST(TimelineTest, PredictionsMustMatchTimings) {
  auto words = std::vector<W>{{"a", 1000, 1200, true, 0.9}};
  auto preds = Predictions(words);
  preds[0].word_index = 3;
  EXPECT_THROW(BuildTimeline(preds, Timings(words), Emotion::kJoy, ShippedLibrary()), Error);
  preds[0].word_index = 0;
  preds[0].word.assign(1, 'b');  // (not = "b": GCC 12 -Wrestrict false positive)
  try {
    BuildTimeline(preds, Timings(words), Emotion::kJoy, ShippedLibrary());
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "[gesture.schedule.word_mismatch] predictions[0]: prediction word 'b' but timing 0 is 'a'");
  }
  preds[0].word = "A";  // case and apostrophe style do not matter
  EXPECT_NO_THROW(BuildTimeline(preds, Timings(words), Emotion::kJoy, ShippedLibrary()));
}

TEST(TimelineTest, SeveralClipsPerEntryAreChosenByWordIndex) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / "gesture_schedule_multi";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const fs::path src = fs::path(GESTURE_SOURCE_ROOT) / "animations";
  for (const auto& e : fs::directory_iterator(src))
    if (e.path().extension() == ".json") fs::copy_file(e.path(), dir / e.path().filename());
  auto clip = nlohmann::json::parse(ReadFile((dir / "joy_high.json").string()));
  clip["name"] = "joy_high_b";
  WriteFileAtomic((dir / "joy_high_b.json").string(), clip.dump());
  auto index = nlohmann::json::parse(ReadFile((dir / "library.json").string()));
  index["clips"]["joy"]["high"] = {"joy_high.json", "joy_high_b.json"};
  WriteFileAtomic((dir / "library.json").string(), index.dump());
  auto lib =
      animation::LoadLibrary((dir / "library.json").string(),
                             animation::LoadRobotLimits(std::string(GESTURE_TEST_DATA) + "/animation/robot.urdf"));
  std::vector<W> words = {{"a", 1000, 1200, true, 0.9}, {"b", 3000, 3200, true, 0.9}, {"c", 5000, 5200, true, 0.9}};
  for (int run = 0; run < 2; ++run) {
    Timeline tl = BuildTimeline(Predictions(words), Timings(words), Emotion::kJoy, lib, {.audio_end_ms = 7000});
    ASSERT_EQ(tl.gestures().size(), 3u);
    EXPECT_EQ(tl.gestures()[0].clip, "joy_high");
    EXPECT_EQ(tl.gestures()[1].clip, "joy_high_b");
    EXPECT_EQ(tl.gestures()[2].clip, "joy_high");
  }
  fs::remove_all(dir);
}

// Peak joint speed of the sampled targets over a timeline, as a fraction of each joint's limit (worst joint).
double WorstSpeedFraction(const Timeline& tl, const animation::RobotLimits& robot, std::string* joint) {
  const double dt = 0.001;
  double worst = 0;
  auto prev = tl.Sample(0);
  for (double t = dt; t <= tl.duration_s(); t += dt) {
    auto cur = tl.Sample(t);
    for (size_t j = 0; j < cur.positions.size(); ++j) {
      const double f = std::abs(cur.positions[j] - prev.positions[j]) / dt / robot.joints[j].velocity;
      if (f > worst) worst = f, *joint = robot.joints[j].name;
    }
    prev = cur;
  }
  return worst;
}

TEST(TimelineTest, TargetsStayWithinLimitsAndNearVelocityLimits) {
  const auto& robot = ShippedLibrary().robot();
  for (Emotion e : kAllEmotions) {
    Timeline tl = Build({{"a", 1500, 1800, true, 1.0}, {"b", 4000, 4300, true, 0.55}, {"c", 7000, 7300, true, 0.1}}, e,
                        {.audio_end_ms = 9500});
    std::string joint;
    const double worst = WorstSpeedFraction(tl, robot, &joint);
    // Clips are validated against the limits; the additive idle layer adds a little.
    EXPECT_LE(worst, 1.05) << EmotionName(e) << " " << joint;
    for (double t = 0; t < tl.duration_s(); t += 0.01) {
      auto s = tl.Sample(t);
      for (size_t j = 0; j < s.positions.size(); ++j) {
        EXPECT_GE(s.positions[j], robot.joints[j].lower);
        EXPECT_LE(s.positions[j], robot.joints[j].upper);
      }
    }
  }
}

TEST(TimelineTest, CutsKeepTheFadeWithinTheVelocityBudget) {
  // A cut fades the earlier gesture while the later one prepares; report the worst speed of that blend.
  const auto& robot = ShippedLibrary().robot();
  double worst_all = 0;
  for (Emotion e : kAllEmotions) {
    const auto& clip = *ShippedLibrary().ClipsFor(e, "high")[0];
    // the second gesture starts just after the first one's relax point
    const double onset_a = 1500;
    const double start_a = onset_a - 80 - clip.sync().stroke * 1000;
    const double onset_b = start_a + clip.sync().relax * 1000 + 10 + 80 + clip.sync().stroke * 1000;
    Timeline tl = Build({{"a", onset_a, onset_a + 200, true, 0.9}, {"b", onset_b, onset_b + 200, true, 0.9}}, e,
                        {.audio_end_ms = onset_b + 3000});
    ASSERT_EQ(tl.gestures().size(), 2u) << EmotionName(e);
    EXPECT_EQ(tl.gestures()[0].adjustment, kAdjustCutByNext) << EmotionName(e);
    std::string joint;
    const double worst = WorstSpeedFraction(tl, robot, &joint);
    worst_all = std::max(worst_all, worst);
    EXPECT_LE(worst, 1.6) << EmotionName(e) << " " << joint;
  }
  RecordProperty("worst_speed_fraction_with_cuts", std::to_string(worst_all));
  std::printf("worst joint speed / limit with cuts: %.3f\n", worst_all);
}

// Peak time (ms, 1 ms sampling) of direction * target of a joint over [from, to].
double PeakMs(const Timeline& tl, const std::string& joint, int direction, double from, double to) {
  const int j = JointIndex(tl, joint);
  double best = -1e300, best_t = from;
  for (double t = from; t <= to; t += 1.0) {
    const double v = direction * tl.Sample(t / 1000.0).positions[static_cast<size_t>(j)];
    if (v > best) best = v, best_t = t;
  }
  return best_t;
}

int Direction(const animation::Clip& clip) {
  const auto& track = clip.tracks()[static_cast<size_t>(clip.TrackIndex(clip.stroke_joint()))];
  return track.ValueAt(clip.sync().stroke) > track.ValueAt(0.0) ? 1 : -1;
}

TEST(TimelineTest, CoarticulationKeepsCloseGesturesAndTheirStrokes) {
  // 450 ms apart: the second preparation starts before the first relax point; both are kept.
  Timeline tl =
      Build({{"so", 1000, 1200, true, 0.5}, {"happy", 1450, 1650, true, 0.9}}, Emotion::kJoy, {.audio_end_ms = 4000});
  ASSERT_EQ(tl.gestures().size(), 2u) << (tl.dropped().empty() ? "" : tl.dropped()[0].reason);
  // The same pair without co-articulation loses the weaker gesture.
  Timeline without = Build({{"so", 1000, 1200, true, 0.5}, {"happy", 1450, 1650, true, 0.9}}, Emotion::kJoy,
                           {.audio_end_ms = 4000, .coarticulate = false});
  EXPECT_EQ(without.gestures().size(), 1u);
  EXPECT_TRUE(tl.dropped().empty());
  const auto& so = tl.gestures()[0];
  const auto& happy = tl.gestures()[1];
  EXPECT_EQ(so.adjustment, kAdjustBlendedIntoNext);
  EXPECT_EQ(happy.adjustment, kAdjustCoarticulated);
  EXPECT_EQ(happy.coarticulated_from, 0);
  // The hand-over waits for the first stroke; the first is gone when the second strokes.
  EXPECT_GE(happy.entry_ms, so.planned_stroke_ms);
  EXPECT_DOUBLE_EQ(so.fade_start_ms, happy.entry_ms);
  EXPECT_LE(so.end_ms, happy.CommandedStrokeMs());
  EXPECT_DOUBLE_EQ(so.WeightAt(happy.CommandedStrokeMs()), 0.0);
  EXPECT_DOUBLE_EQ(happy.WeightAt(happy.CommandedStrokeMs()), 1.0);
  EXPECT_DOUBLE_EQ(happy.WeightAt(happy.entry_ms - 1.0), 0.0);
  // Both strokes stay the peaks of their stroke joint, near where they are commanded.
  for (const auto* g : {&so, &happy}) {
    const double from = std::max(g->entry_ms, g->CommandedStrokeMs() - 250.0);
    const double peak = PeakMs(tl, g->clip_ptr->stroke_joint(), Direction(*g->clip_ptr), from,
                               std::min(g->end_ms, g->CommandedStrokeMs() + 300.0));
    EXPECT_NEAR(peak, g->CommandedStrokeMs(), 20.0) << g->word;
  }
  // And no joint is commanded faster than its limit (idle layer included: 5% slack as for single clips).
  std::string joint;
  EXPECT_LE(WorstSpeedFraction(tl, ShippedLibrary().robot(), &joint), 1.05) << joint;
}

TEST(TimelineTest, CoarticulationDropsWhatTheJointsCannotReach) {
  // 60 ms apart: no time to go from one stroke to the next.
  Timeline tl =
      Build({{"so", 1000, 1060, true, 0.9}, {"big", 1060, 1300, true, 0.5}}, Emotion::kJoy, {.audio_end_ms = 4000});
  ASSERT_EQ(tl.gestures().size(), 1u);
  EXPECT_EQ(tl.gestures()[0].word, "so");
  ASSERT_EQ(tl.dropped().size(), 1u);
  EXPECT_EQ(tl.dropped()[0].word, "big");
  EXPECT_EQ(tl.dropped()[0].reason_id, kDropUnreachable);
  EXPECT_NE(tl.dropped()[0].reason.find("co-articulation: "), std::string::npos) << tl.dropped()[0].reason;
}

TEST(TimelineTest, DroppingABlendedGestureRestoresTheOneBefore) {
  // "b" blends from "a"; "c", 60 ms after "b" and stronger, cannot blend from "b": "b" goes, "a" gets its own
  // fade back and then blends into "c" or is cut by it, never left fading towards the dropped "b".
  Timeline tl = Build({{"a", 1000, 1200, true, 0.5}, {"b", 1300, 1360, true, 0.5}, {"c", 1360, 1600, true, 0.9}},
                      Emotion::kJoy, {.audio_end_ms = 4000});
  bool b_dropped = false;
  for (const auto& d : tl.dropped()) b_dropped |= d.word == "b";
  EXPECT_TRUE(b_dropped);
  ASSERT_FALSE(tl.gestures().empty());
  const auto& a = tl.gestures()[0];
  ASSERT_EQ(a.word, "a");
  for (const auto& g : tl.gestures()) EXPECT_NE(g.word, "b");
  if (tl.gestures().size() == 2) {
    const auto& c = tl.gestures()[1];
    EXPECT_EQ(c.word, "c");
    if (c.adjustment == kAdjustCoarticulated) {
      EXPECT_EQ(c.coarticulated_from, a.word_index);
      EXPECT_DOUBLE_EQ(a.fade_start_ms, c.entry_ms);
    }
  }
}

TEST(TimelineTest, EntersLateAtTheAudioStartWhenReachable) {
  // joy_high needs 400 ms before its stroke; onset 300 cannot be shifted into the band, so the clip is entered
  // part-way, faded in from home at 0. Onset 60: the stroke would be commanded at -20 ms: dropped.
  Timeline late = Build({{"oh", 300, 500, true, 0.9}}, Emotion::kJoy, {.audio_end_ms = 3000});
  ASSERT_EQ(late.gestures().size(), 1u);
  const auto& g = late.gestures()[0];
  EXPECT_EQ(g.adjustment, kAdjustEnteredLate);
  EXPECT_DOUBLE_EQ(g.entry_ms, 0.0);
  EXPECT_DOUBLE_EQ(g.planned_stroke_ms, 220.0);
  EXPECT_DOUBLE_EQ(g.full_weight_ms, g.CommandedStrokeMs());
  EXPECT_NEAR(PeakMs(late, g.clip_ptr->stroke_joint(), Direction(*g.clip_ptr), 0.0, 500.0), 220.0, 20.0);
  Timeline too_early = Build({{"oh", 60, 300, true, 0.9}}, Emotion::kJoy, {.audio_end_ms = 3000});
  EXPECT_TRUE(too_early.gestures().empty());
  ASSERT_EQ(too_early.dropped().size(), 1u);
  EXPECT_EQ(too_early.dropped()[0].reason_id, kDropBeforeStart);
}

TEST(TimelineTest, KeptNeighboursNeverShareAVariantAfterADrop) {
  // Words 0 and 2 would both get variant [0] (by word index); word 1, 60 ms after word 0 and no stronger, is
  // dropped, so the choice is made again against the kept neighbour.
  Timeline tl = Build({{"a", 1000, 1060, true, 0.9}, {"b", 1060, 1300, true, 0.9}, {"c", 3000, 3300, true, 0.9}},
                      Emotion::kAnger, {.audio_end_ms = 5000});
  ASSERT_EQ(tl.dropped().size(), 1u);
  EXPECT_EQ(tl.dropped()[0].word, "b");
  ASSERT_EQ(tl.gestures().size(), 2u);
  EXPECT_NE(tl.gestures()[0].clip, tl.gestures()[1].clip);
  EXPECT_EQ(tl.gestures()[0].bin, tl.gestures()[1].bin);
}

// Each sample of a long utterance weighs the few gestures and beat runs that can be active then (SpanIndex), never
// every one before it, so that playing it costs time linear in its length (docs/scheduling.md, "Cost of long
// inputs"). A scan from the first gesture would weigh hundreds per sample here.
TEST(TimelineTest, ASampleOfALongUtteranceWeighsOnlyTheGesturesNearIt) {
  constexpr int kWords = 1200;
  auto long_utterance = [&](bool gestures, bool beats) {
    std::vector<W> words;
    ScheduleParams params;
    for (int i = 0; i < kWords; ++i) {
      const double start = 400.0 * i + 200.0;
      words.push_back({"word", start, start + 300.0, gestures && i % 3 == 0, 0.2 + 0.6 * ((i / 3) % 2)});
      if (beats && i % 8 < 4) params.beat_events.push_back({start + 150.0, 0.9, "word", i});  // runs of 4
    }
    params.audio_end_ms = 400.0 * kWords + 1000.0;
    return Build(words, Emotion::kJoy, params);
  };
  // Candidates asked for over one playback every 10 ms, and the samples at which something is active.
  auto weighed = [](const Timeline& tl, auto&& active) {
    const size_t before = SpanIndex::CandidatesOnThisThread();
    size_t samples = 0, with_one = 0;
    for (double t = 0.0; t < tl.duration_s(); t += 0.01, ++samples) {
      tl.Sample(t);
      with_one += active(t * 1000.0) ? 1 : 0;
    }
    return std::array<size_t, 3>{SpanIndex::CandidatesOnThisThread() - before, samples, with_one};
  };

  const Timeline gestures = long_utterance(true, false);
  ASSERT_GT(gestures.gestures().size(), 300u);
  const auto [g_weighed, g_samples, g_active] = weighed(gestures, [&](double t_ms) {
    return std::any_of(gestures.gestures().begin(), gestures.gestures().end(),
                       [&](const ScheduledGesture& g) { return g.WeightAt(t_ms) > 0.0; });
  });
  ASSERT_GT(g_active, g_samples / 2);
  EXPECT_GE(g_weighed, g_active);  // every sample with a gesture active asked the index
  EXPECT_LE(g_weighed, 4 * g_samples) << g_weighed << " gestures weighed over " << g_samples << " samples";

  const Timeline beats = long_utterance(false, true);
  const auto& runs = beats.beat_layer().curve().runs();
  ASSERT_GT(runs.size(), 100u);
  const auto [b_weighed, b_samples, b_active] = weighed(beats, [&](double t_ms) {
    return std::any_of(runs.begin(), runs.end(), [&](const auto& r) { return r.from_ms <= t_ms && t_ms < r.to_ms; });
  });
  ASSERT_GT(b_active, 0u);
  EXPECT_GE(b_weighed, b_active);
  EXPECT_LE(b_weighed, 4 * b_samples) << b_weighed << " runs weighed over " << b_samples << " samples";
}

}  // namespace
}  // namespace gesture::schedule
