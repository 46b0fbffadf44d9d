// timing.json written and read back: every field, a round trip, the bands re-evaluated, and clear errors for
// broken files.
#include "report/timing_report.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "report/test_timing.h"
#include "support/temp_dir.h"

namespace gesture::report {
namespace {

using fixture::Gesture;
using fixture::ThreeGestures;

TEST(TimingReportTest, ReadsEveryField) {
  const TimingReport f = ParseTimingReport(ThreeGestures().dump(2), "t.json");
  ASSERT_EQ(f.gestures.size(), 3u);
  const MeasuredStroke& g = f.gestures[1];
  EXPECT_EQ(g.planned.word, "wave");
  EXPECT_EQ(g.planned.word_index, 2);
  EXPECT_EQ(g.planned.clip, "joy_mid");
  EXPECT_EQ(g.planned.stroke_joint, "neck_pitch");
  EXPECT_DOUBLE_EQ(g.planned.word_onset_ms, 1000.0);
  EXPECT_DOUBLE_EQ(g.planned.start_ms, 230.0);
  EXPECT_DOUBLE_EQ(g.planned.planned_stroke_ms, 700.0);
  EXPECT_DOUBLE_EQ(g.sim_stroke_ms, 700.0);
  EXPECT_DOUBLE_EQ(g.delta_ms, -300.0);
  EXPECT_EQ(g.band, Band::kLenient);
  ASSERT_TRUE(g.frame_stroke_ms.has_value());
  EXPECT_DOUBLE_EQ(*g.frame_stroke_ms, 705.0);
  EXPECT_EQ(f.summary.gestures, 3);
  EXPECT_EQ(f.summary.tight, 2);
  EXPECT_DOUBLE_EQ(f.summary.frame_period_ms, 33.3);
  EXPECT_TRUE(f.summary.pass);
  EXPECT_DOUBLE_EQ(f.bands.tight_min_ms, -160.0);
  EXPECT_DOUBLE_EQ(f.bands.lenient_abs_ms, 500.0);
}

TEST(TimingReportTest, NullFrameStrokeOfANoVideoRender) {
  auto doc = ThreeGestures();
  doc["gestures"][0]["frame_stroke_ms"] = nullptr;
  doc["gestures"][0]["frame_delta_ms"] = nullptr;
  doc["summary"]["max_sim_frame_disagreement_ms"] = nullptr;
  const TimingReport f = ParseTimingReport(doc.dump(), "t.json");
  EXPECT_FALSE(f.gestures[0].frame_stroke_ms.has_value());
  EXPECT_FALSE(f.summary.max_sim_frame_disagreement_ms.has_value());
}

TEST(TimingReportTest, BandsFollowTheRule) {
  const BandLimits limits;
  EXPECT_EQ(Classify(0.0, limits), Band::kTight);
  EXPECT_EQ(Classify(-160.0, limits), Band::kTight);
  EXPECT_EQ(Classify(0.1, limits), Band::kLenient);
  EXPECT_EQ(Classify(-160.1, limits), Band::kLenient);
  EXPECT_EQ(Classify(500.0, limits), Band::kLenient);
  EXPECT_EQ(Classify(-500.1, limits), Band::kMiss);
  EXPECT_EQ(Classify(-100.0, {.tight_min_ms = -50.0, .tight_max_ms = 0.0, .lenient_abs_ms = 80.0}), Band::kMiss);
}

TEST(TimingReportTest, GesturesOutsideTheRequiredBand) {
  const TimingReport f = ParseTimingReport(ThreeGestures().dump(), "t.json");
  EXPECT_TRUE(GesturesOutsideBand(f, RequiredBand::kLenient).empty());
  EXPECT_EQ(GesturesOutsideBand(f, RequiredBand::kTight), std::vector<int>{1});
  EXPECT_EQ(RequiredBandFromName("tight"), RequiredBand::kTight);
  EXPECT_EQ(RequiredBandFromName("lenient"), RequiredBand::kLenient);
  EXPECT_FALSE(RequiredBandFromName("miss").has_value());
}

TEST(TimingReportTest, UsesTheBandsTheFileRecords) {
  auto doc = ThreeGestures();
  // With a lenient band of 250 ms, the -300 ms gesture is a miss; the file must say so to be valid.
  doc["summary"]["bands"]["lenient_abs_ms"] = 250.0;
  doc["gestures"][1]["band"] = "miss";
  const TimingReport f = ParseTimingReport(doc.dump(), "t.json");
  EXPECT_EQ(GesturesOutsideBand(f, RequiredBand::kLenient), std::vector<int>{1});
}

std::string ErrorOf(const std::string& text) {
  try {
    ParseTimingReport(text, "out/timing.json");
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "report.input");
    return e.what();
  }
  return "(no error)";
}

TEST(TimingReportTest, ErrorsNameFileAndField) {
  auto doc = ThreeGestures();
  doc["gestures"][2].erase("sim_stroke_ms");
  EXPECT_EQ(ErrorOf(doc.dump()),
            "[gesture.report.input] out/timing.json: gestures[2].sim_stroke_ms: required field is missing");

  doc = ThreeGestures();
  doc["gestures"][0]["delta_ms"] = "soon";
  EXPECT_EQ(ErrorOf(doc.dump()),
            "[gesture.report.input] out/timing.json: gestures[0].delta_ms: expected a number, got string");

  doc = ThreeGestures();
  doc["gestures"][0]["band"] = "lenient";
  EXPECT_EQ(ErrorOf(doc.dump()),
            "[gesture.report.input] out/timing.json: gestures[0].band: recorded band \"lenient\" but delta_ms -80.0 "
            "is \"tight\" under summary.bands");

  doc = ThreeGestures();
  doc["gestures"][0]["band"] = "close";
  EXPECT_NE(ErrorOf(doc.dump()).find("gestures[0].band: expected \"tight\", \"lenient\" or \"miss\""),
            std::string::npos);

  doc = ThreeGestures();
  doc["summary"]["gestures"] = 4;
  EXPECT_EQ(ErrorOf(doc.dump()),
            "[gesture.report.input] out/timing.json: summary.gestures: says 4 gestures but \"gestures\" lists 3");

  doc = ThreeGestures();
  doc["summary"].erase("bands");
  EXPECT_EQ(ErrorOf(doc.dump()), "[gesture.report.input] out/timing.json: summary.bands: required field is missing");

  EXPECT_EQ(ErrorOf("[1, 2]"),
            "[gesture.report.input] out/timing.json: expected a timing.json object with \"gestures\" and \"summary\"");
  EXPECT_NE(ErrorOf("{\n\"gestures\": [\n,]}").find("out/timing.json:3:"), std::string::npos);
  // A number too large for a double names file and line, not the JSON library's exception text.
  const std::string overflow = ErrorOf("{\n\"gestures\": [],\n\"summary\": 1e999}");
  EXPECT_NE(overflow.find("out/timing.json:3:"), std::string::npos) << overflow;
  EXPECT_NE(overflow.find("1e999 is out of range"), std::string::npos) << overflow;
  EXPECT_EQ(overflow.find("json.exception"), std::string::npos) << overflow;
}

TEST(TimingReportTest, UnreadableFileIsAReadError) {
  const std::string dir = gesture::testing::TempDir("report");
  const std::string paths[] = {dir + "/missing.json", dir};
  for (const std::string& path : paths) {
    try {
      ReadTimingReport(path);
      ADD_FAILURE() << "no error for " << path;
    } catch (const Error& e) {
      EXPECT_EQ(e.id(), "report.read");
      EXPECT_EQ(e.where().file, path);
    }
  }
  gesture::testing::WriteBytes(dir + "/timing.json", ThreeGestures().dump());
  EXPECT_EQ(ReadTimingReport(dir + "/timing.json").gestures.size(), 3u);
}

// Synchrony scores are optional: a report without them reads with no sync summary; present ones are read and
// range-checked.
TEST(TimingReportTest, SyncScoresAreOptional) {
  const TimingReport old = ParseTimingReport(ThreeGestures().dump(2), "t.json");
  EXPECT_FALSE(old.summary.sync.has_value());

  nlohmann::json doc = ThreeGestures();
  doc["summary"]["beat_consistency"] = 0.512;
  doc["summary"]["beat_align"] = nullptr;
  doc["summary"]["sync_counts"] = {
      {"audio_onsets", 9}, {"bc_motion_beats", 14}, {"beat_align_motion_beats", 6}, {"joints", 3}};
  const TimingReport f = ParseTimingReport(doc.dump(2), "t.json");
  ASSERT_TRUE(f.summary.sync.has_value());
  const SyncSummary& y = *f.summary.sync;
  ASSERT_TRUE(y.beat_consistency.has_value());
  EXPECT_DOUBLE_EQ(*y.beat_consistency, 0.512);
  EXPECT_FALSE(y.beat_align.has_value());
  EXPECT_EQ(y.audio_onsets, 9);
  EXPECT_EQ(y.bc_motion_beats, 14);
  EXPECT_EQ(y.beat_align_motion_beats, 6);
  EXPECT_EQ(y.joints, 3);
  // Written before the chance level and the beat count: those read as not recorded.
  EXPECT_FALSE(y.beat_consistency_control.has_value());
  EXPECT_FALSE(y.beat_align_control.has_value());
  EXPECT_FALSE(y.beats.has_value());
  EXPECT_FALSE(y.beats_per_second.has_value());

  doc["summary"]["beat_consistency_control"] = 0.478;
  doc["summary"]["beat_align_control"] = nullptr;
  doc["summary"]["beats"] = 7;
  doc["summary"]["beats_per_second"] = 1.19;
  const SyncSummary z = *ParseTimingReport(doc.dump(2), "t.json").summary.sync;
  ASSERT_TRUE(z.beat_consistency_control.has_value());
  EXPECT_DOUBLE_EQ(*z.beat_consistency_control, 0.478);
  EXPECT_FALSE(z.beat_align_control.has_value());
  EXPECT_EQ(z.beats, 7);
  EXPECT_EQ(z.beats_per_second, 1.19);

  // Any synchrony field alone makes a sync summary (the writer never drops one it read).
  nlohmann::json only_beats = ThreeGestures();
  only_beats["summary"]["beats"] = 0;
  const TimingReport b = ParseTimingReport(only_beats.dump(2), "t.json");
  ASSERT_TRUE(b.summary.sync.has_value());
  EXPECT_EQ(b.summary.sync->beats, 0);
  EXPECT_FALSE(b.summary.sync->beat_consistency.has_value());
}

TEST(TimingReportTest, SyncScoreOutsideUnitRangeIsAnError) {
  nlohmann::json doc = ThreeGestures();
  doc["summary"]["beat_align"] = 1.5;
  try {
    ParseTimingReport(doc.dump(2), "t.json");
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "report.input");
    EXPECT_EQ(e.where().field, "summary.beat_align");
  }
  doc = ThreeGestures();
  doc["summary"]["sync_counts"] = {{"audio_onsets", "nine"}};
  EXPECT_THROW(ParseTimingReport(doc.dump(2), "t.json"), Error);
}

// The chance levels are scores like the scores; the beat count and rate are counts and rates.
TEST(TimingReportTest, BadControlOrBeatCountIsAnError) {
  struct Case {
    const char* key;
    nlohmann::json value;
    const char* error;
  };
  for (const Case& c : {Case{"beat_consistency_control", -0.1,
                             "summary.beat_consistency_control: expected a score "
                             "in [0, 1]"},
                        Case{"beat_align_control", 1.2, "summary.beat_align_control: expected a score in [0, 1]"},
                        Case{"beats", -3, "summary.beats: expected a count >= 0"},
                        Case{"beats", 2.5, "summary.beats: expected an integer, got number"},
                        Case{"beats_per_second", -0.5, "summary.beats_per_second: expected a rate >= 0"},
                        Case{"beats_per_second", "fast", "summary.beats_per_second: expected a number, got string"}}) {
    nlohmann::json doc = ThreeGestures();
    doc["summary"]["beat_consistency"] = 0.5;
    doc["summary"][c.key] = c.value;
    EXPECT_EQ(ErrorOf(doc.dump(2)), "[gesture.report.input] out/timing.json: " + std::string(c.error)) << c.key;
  }
}

// The writer's output reads back to the same report, and writing that again gives the same bytes: one format,
// one owner.
TEST(TimingReportTest, RoundTripIsExact) {
  nlohmann::json measured = ThreeGestures();
  measured["summary"]["frames_unmeasured"] = 0;
  nlohmann::json unmeasured = ThreeGestures();
  unmeasured["gestures"][0]["frame_stroke_ms"] = nullptr;
  unmeasured["gestures"][0]["frame_delta_ms"] = nullptr;
  unmeasured["gestures"][0]["frame_reason"] = "occluded";
  unmeasured["summary"]["frames_unmeasured"] = 1;
  unmeasured["summary"]["beat_consistency"] = 0.512;
  unmeasured["summary"]["beat_align"] = 0.25;
  unmeasured["summary"]["beat_consistency_control"] = 0.478;
  unmeasured["summary"]["beat_align_control"] = 0.105;
  unmeasured["summary"]["sync_counts"] = {
      {"audio_onsets", 9}, {"bc_motion_beats", 14}, {"beat_align_motion_beats", 6}, {"joints", 3}};
  nlohmann::json with_beats = unmeasured;
  with_beats["summary"]["beat_align"] = nullptr;
  with_beats["summary"]["beat_align_control"] = nullptr;
  with_beats["summary"]["beats"] = 7;
  with_beats["summary"]["beats_per_second"] = 1.19;
  for (const nlohmann::json& doc : {measured, unmeasured, with_beats}) {
    const TimingReport first = TimingReportFromJson(doc, "t.json");
    const nlohmann::json written = TimingReportToJson(first);
    EXPECT_EQ(written, doc);
    const TimingReport second = ParseTimingReport(written.dump(2), "t.json");
    EXPECT_EQ(TimingReportToJson(second).dump(2), written.dump(2));
  }
}

// The delivered video's section: absent in a --no-video render, every field read back, the same bytes written.
TEST(TimingReportTest, VideoSectionRoundTrip) {
  EXPECT_FALSE(ParseTimingReport(ThreeGestures().dump(), "t.json").video.has_value());
  EXPECT_FALSE(TimingReportToJson(ParseTimingReport(ThreeGestures().dump(), "t.json")).contains("video"));
  for (bool pass : {true, false}) {
    nlohmann::json doc = ThreeGestures();
    doc["summary"]["frames_unmeasured"] = 0;
    doc["video"] = fixture::VideoSection(pass);
    doc["video"]["audio_correlation"] = nullptr;  // a silent speech.wav
    const TimingReport r = ParseTimingReport(doc.dump(2), "t.json");
    ASSERT_TRUE(r.video.has_value());
    const VideoCheck& v = *r.video;
    EXPECT_EQ(v.pass, pass);
    ASSERT_TRUE(v.av_offset_ms && v.audio_lag_ms);
    EXPECT_DOUBLE_EQ(*v.audio_lag_ms, pass ? 0.02 : 40.0);
    EXPECT_FALSE(v.audio_correlation.has_value());
    EXPECT_EQ(v.frames, 178);
    EXPECT_EQ(v.expected_frames, 178);
    EXPECT_EQ(v.stroke_frames, 3);
    EXPECT_DOUBLE_EQ(v.max_stroke_frame_diff, 0.51);
    EXPECT_EQ(v.matched_onsets, pass ? 32 : 6);
    EXPECT_EQ(v.speech_onsets, 35);
    EXPECT_EQ(v.audio_onsets_match, pass);
    EXPECT_DOUBLE_EQ(v.limits.stroke_frame_diff, 3.0);
    EXPECT_DOUBLE_EQ(v.limits.onset_match, 0.8);
    EXPECT_EQ(v.failures.size(), pass ? 0u : 2u);
    EXPECT_EQ(TimingReportToJson(r), doc);
    // The verdict: a video that failed fails the report like a missed stroke.
    EXPECT_EQ(TimingReportPasses(r), pass);
  }
}

TEST(TimingReportTest, VideoSectionErrorsNameTheField) {
  auto with = [](const char* key, nlohmann::json value) {
    nlohmann::json doc = ThreeGestures();
    doc["video"] = fixture::VideoSection();
    doc["video"][key] = std::move(value);
    return doc.dump();
  };
  EXPECT_EQ(ErrorOf(with("frames", "178")),
            "[gesture.report.input] out/timing.json: video.frames: expected an integer, got string");
  EXPECT_EQ(ErrorOf(with("stroke_frames_match", 1)),
            "[gesture.report.input] out/timing.json: video.stroke_frames_match: expected true or false, got number");
  EXPECT_EQ(ErrorOf(with("failures", {"late", 3})),
            "[gesture.report.input] out/timing.json: video.failures[1]: expected a string");
  EXPECT_EQ(ErrorOf(with("failures", {"audio lag +40.0 ms"})),
            "[gesture.report.input] out/timing.json: video.pass: is true but failures are listed");
  EXPECT_EQ(ErrorOf(with("matched_onsets", 36)),
            "[gesture.report.input] out/timing.json: video.matched_onsets: says 36 matched of 35 speech onsets");
  EXPECT_EQ(ErrorOf(with("frames", -1)), "[gesture.report.input] out/timing.json: video.frames: expected a count >= 0");
  EXPECT_EQ(ErrorOf(with("audio_correlation", 1.5)),
            "[gesture.report.input] out/timing.json: video.audio_correlation: expected a correlation in [-1, 1]");
  nlohmann::json doc = ThreeGestures();
  doc["video"] = fixture::VideoSection();
  doc["video"]["limits"].erase("onset_match");
  EXPECT_EQ(ErrorOf(doc.dump()),
            "[gesture.report.input] out/timing.json: video.limits.onset_match: required field is missing");
  doc["video"] = "passed";
  EXPECT_EQ(ErrorOf(doc.dump()), "[gesture.report.input] out/timing.json: video: expected an object, got string");
}

// What the measurement fills in but timing.json does not record stays at its default when read back.
TEST(TimingReportTest, UnrecordedPlanFieldsReadAsDefaults) {
  TimingReport r;
  r.summary.frame_period_ms = 1000.0 / 30.0;
  r.summary.gestures = 1;
  r.summary.tight = 1;
  r.summary.pass = true;
  MeasuredStroke m;
  m.planned = {.word = "wave",
               .word_index = 3,
               .word_onset_ms = 812.04,
               .clip = "joy_high",
               .stroke_joint = "neck_pitch",
               .stroke_direction = -1,
               .start_ms = 400.0,
               .entry_ms = 420.0,
               .planned_stroke_ms = 732.0,
               .end_ms = 1400.0};
  m.sim_stroke_ms = 780.0;
  m.delta_ms = m.sim_stroke_ms - m.planned.word_onset_ms;
  m.band = Band::kTight;
  r.gestures.push_back(m);
  const TimingReport back = TimingReportFromJson(TimingReportToJson(r), "t.json");
  ASSERT_EQ(back.gestures.size(), 1u);
  EXPECT_DOUBLE_EQ(back.gestures[0].planned.word_onset_ms, 812.0);  // rounded to 0.1 ms
  EXPECT_EQ(back.gestures[0].planned.stroke_direction, 0);
  EXPECT_DOUBLE_EQ(back.gestures[0].planned.end_ms, 0.0);
  EXPECT_FALSE(back.gestures[0].frame_stroke_ms.has_value());
  EXPECT_DOUBLE_EQ(back.summary.frame_period_ms, 33.3);
}

TEST(TimingReportTest, IntegersOutsideIntRangeAreRefused) {
  auto doc = ThreeGestures();
  doc["gestures"][0]["word_index"] = 4294967297LL;  // 2^32 + 1 must not wrap to 1
  EXPECT_NE(ErrorOf(doc.dump()).find("gestures[0].word_index: expected an integer in"), std::string::npos);
}

// The synchrony scores are written only when set: rounded to 3 decimals, null when undefined.
TEST(TimingReportTest, SyncScoresInTheSummary) {
  TimingReport report;
  report.summary.frame_period_ms = 1000.0 / 30.0;
  EXPECT_FALSE(TimingReportToJson(report)["summary"].contains("beat_consistency"));
  report.summary.sync = SyncSummary{.beat_consistency = 0.51249,
                                    .beat_align = std::nullopt,
                                    .beat_consistency_control = 0.47751,
                                    .beat_align_control = std::nullopt,
                                    .audio_onsets = 9,
                                    .bc_motion_beats = 14,
                                    .beat_align_motion_beats = 6,
                                    .joints = 3};
  const nlohmann::json summary = TimingReportToJson(report)["summary"];
  EXPECT_DOUBLE_EQ(summary["beat_consistency"].get<double>(), 0.512);
  EXPECT_TRUE(summary["beat_align"].is_null());
  EXPECT_DOUBLE_EQ(summary["beat_consistency_control"].get<double>(), 0.478);
  EXPECT_TRUE(summary["beat_align_control"].is_null());
  EXPECT_EQ(
      summary["sync_counts"],
      nlohmann::json({{"audio_onsets", 9}, {"bc_motion_beats", 14}, {"beat_align_motion_beats", 6}, {"joints", 3}}));
  // The beat count and rate only when recorded; the rate to 0.01.
  EXPECT_FALSE(summary.contains("beats"));
  EXPECT_FALSE(summary.contains("beats_per_second"));
  report.summary.sync->beats = 7;
  report.summary.sync->beats_per_second = 7 / 5.876;
  const nlohmann::json with_beats = TimingReportToJson(report)["summary"];
  EXPECT_EQ(with_beats["beats"], 7);
  EXPECT_DOUBLE_EQ(with_beats["beats_per_second"].get<double>(), 1.19);
}

}  // namespace
}  // namespace gesture::report
