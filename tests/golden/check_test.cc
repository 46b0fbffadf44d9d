// `gesture check` as a function: the file it reads, the band verdict, the golden comparison, and the printed
// report line by line.
#include "golden/check.h"

#include <gtest/gtest.h>

#include "core/error.h"
#include "report/test_timing.h"
#include "support/temp_dir.h"

namespace gesture::golden {
namespace {

using report::fixture::ThreeGestures;

std::string WriteReport(const std::string& dir, const std::string& name, const nlohmann::json& doc) {
  const std::string path = dir + "/" + name;
  gesture::testing::WriteBytes(path, doc.dump(2));
  return path;
}

TEST(CheckTest, AFolderMeansItsTimingJson) {
  const std::string dir = gesture::testing::TempDir("golden_check");
  WriteReport(dir, "timing.json", ThreeGestures());
  const CheckResult r = RunCheck({.input = dir});
  EXPECT_EQ(r.timing_path, dir + "/timing.json");
  EXPECT_EQ(r.report.gestures.size(), 3u);
  EXPECT_TRUE(r.outside_band.empty());
  EXPECT_FALSE(r.comparison.has_value());
  EXPECT_TRUE(r.pass());
}

TEST(CheckTest, TheTightBandFailsTheLenientGesture) {
  const std::string dir = gesture::testing::TempDir("golden_check");
  const std::string path = WriteReport(dir, "t.json", ThreeGestures());
  const CheckResult r = RunCheck({.input = path, .band = report::RequiredBand::kTight});
  EXPECT_EQ(r.outside_band, std::vector<int>{1});
  EXPECT_FALSE(r.pass());
  const std::string text = FormatCheck(r);
  EXPECT_NE(text.find("band tight (-160 <= delta <= 0 ms): FAIL, 1 outside\n"), std::string::npos) << text;
  EXPECT_NE(text.find("FAIL 'wave' (word 2, clip joy_mid): delta -300.0 ms is lenient, outside the tight band "
                      "(-160 <= delta <= 0 ms)\n"),
            std::string::npos)
      << text;
  EXPECT_TRUE(text.ends_with("result: FAIL (1 outside the tight band)\n")) << text;
}

TEST(CheckTest, AGoldenFindingFailsTheCheck) {
  const std::string dir = gesture::testing::TempDir("golden_check");
  auto moved = ThreeGestures();
  moved["gestures"][2]["sim_stroke_ms"] = 1960.0;  // +40 ms, still tight
  moved["gestures"][2]["delta_ms"] = -40.0;
  // No frame stroke there, so the two witnesses cannot disagree (CheckTest.WitnessesApartFailTheCheck).
  moved["gestures"][2]["frame_stroke_ms"] = nullptr;
  moved["gestures"][2]["frame_delta_ms"] = nullptr;
  const std::string actual = WriteReport(dir, "actual.json", moved);
  const std::string golden = WriteReport(dir, "golden.json", ThreeGestures());
  const CheckResult r = RunCheck({.input = actual, .golden = golden});
  ASSERT_TRUE(r.comparison.has_value());
  EXPECT_EQ(r.comparison->findings.size(), 1u);
  EXPECT_FALSE(r.pass());
  const std::string text = FormatCheck(r);
  EXPECT_NE(text.find("golden " + golden + ": 3 matched, 1 findings (tolerance 33.3 ms): FAIL\n"), std::string::npos)
      << text;
  EXPECT_TRUE(text.ends_with("result: FAIL (1 golden findings)\n")) << text;
  EXPECT_TRUE(RunCheck({.input = actual, .golden = golden, .tolerance_ms = 40.0}).pass());
}

// The frame and simulated strokes of a gesture further apart than a frame period (by default) fail the check,
// named with both times; --max-disagreement-ms moves the limit.
TEST(CheckTest, WitnessesApartFailTheCheck) {
  const std::string dir = gesture::testing::TempDir("golden_check");
  auto apart = ThreeGestures();
  apart["gestures"][1]["frame_stroke_ms"] = 740.0;  // the simulation says 700.0
  apart["gestures"][1]["frame_delta_ms"] = -260.0;
  const std::string input = WriteReport(dir, "apart.json", apart);
  const CheckResult r = RunCheck({.input = input});
  EXPECT_EQ(r.disagreeing, std::vector<int>{1});
  EXPECT_NEAR(r.max_disagreement_ms, 33.4, 1e-9);
  EXPECT_FALSE(r.pass());
  const std::string text = FormatCheck(r);
  EXPECT_NE(text.find("FAIL 'wave' (word 2, clip joy_mid): the frames put the stroke at 740.0 ms, the simulation at "
                      "700.0 ms: 40.0 ms apart, more than 33.4 ms\n"),
            std::string::npos)
      << text;
  EXPECT_TRUE(text.ends_with("result: FAIL (1 sim/frame disagreements)\n")) << text;
  EXPECT_TRUE(RunCheck({.input = input, .max_disagreement_ms = 40.0}).pass());
  try {
    RunCheck({.input = input, .max_disagreement_ms = -1.0});
    FAIL() << "expected golden.params";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "golden.params");
    EXPECT_EQ(e.where().field, "max_disagreement_ms");
  }
}

TEST(CheckTest, TableAndSummaryLines) {
  const report::TimingReport r = report::TimingReportFromJson(ThreeGestures(), "t.json");
  const std::string table = FormatGestureTable(r);
  EXPECT_EQ(table.substr(0, table.find('\n')),
            "   #  word             clip               onset   planned       sim     frame    delta  band");
  EXPECT_NE(
      table.find("   2  wave             joy_mid           1000.0     700.0     700.0     705.0   -300.0  lenient\n"),
      std::string::npos)
      << table;
  EXPECT_EQ(FormatSummary(r),
            "summary: 3 gestures: 2 tight, 1 lenient, 0 miss; mean delta -153.3 ms, max |delta| 300.0 ms, mean "
            "actuator lag 0.0 ms, sim/frame disagreement max 5.0 ms\n");
}

// Informational synchrony scores are printed without affecting the verdict.
TEST(CheckTest, SyncScoresArePrintedNotJudged) {
  auto doc = ThreeGestures();
  EXPECT_EQ(FormatSummary(report::TimingReportFromJson(doc, "t.json")).find("sync:"), std::string::npos);
  doc["summary"]["beat_consistency"] = 0.512;
  doc["summary"]["beat_align"] = nullptr;
  doc["summary"]["sync_counts"] = {
      {"audio_onsets", 9}, {"bc_motion_beats", 14}, {"beat_align_motion_beats", 6}, {"joints", 3}};
  const std::string summary = FormatSummary(report::TimingReportFromJson(doc, "t.json"));
  EXPECT_NE(summary.find("sync: beat consistency (BEAT/EMAGE BC) 0.512, BeatAlign (AIST++) n/a; 9 audio onsets, 14 "
                         "joint beats over 3 joints, 6 kinetic beats (not judged)\n"),
            std::string::npos)
      << summary;
}

// With the chance level (sync::ChanceSyncScores) each score shows its lift over chance; a score that is undefined
// has no lift.
TEST(CheckTest, SyncScoresShowTheirLiftOverChance) {
  auto doc = ThreeGestures();
  doc["summary"]["beat_consistency"] = 0.813;
  doc["summary"]["beat_align"] = 0.648;
  doc["summary"]["beat_consistency_control"] = 0.778;
  doc["summary"]["beat_align_control"] = 0.505;
  doc["summary"]["sync_counts"] = {
      {"audio_onsets", 35}, {"bc_motion_beats", 56}, {"beat_align_motion_beats", 17}, {"joints", 5}};
  std::string summary = FormatSummary(report::TimingReportFromJson(doc, "t.json"));
  EXPECT_NE(summary.find("sync: beat consistency (BEAT/EMAGE BC) 0.813, chance 0.778, lift +0.035, BeatAlign "
                         "(AIST++) 0.648, chance 0.505, lift +0.143; 35 audio onsets, 56 joint beats over 5 joints, "
                         "17 kinetic beats (not judged)\n"),
            std::string::npos)
      << summary;
  // Below chance the lift is negative; an undefined score prints n/a.
  doc["summary"]["beat_consistency"] = 0.700;
  doc["summary"]["beat_align"] = nullptr;
  doc["summary"]["beat_align_control"] = nullptr;
  summary = FormatSummary(report::TimingReportFromJson(doc, "t.json"));
  EXPECT_NE(summary.find("sync: beat consistency (BEAT/EMAGE BC) 0.700, chance 0.778, lift -0.078, BeatAlign "
                         "(AIST++) n/a; "),
            std::string::npos)
      << summary;
}

// The delivered video's check: one line when it passed, and a failed one fails the check (exit 1) like a missed
// stroke, each of its failures on a FAIL line.
// The findings as data: what each is about and the line the report prints after "FAIL ", in its order.
TEST(CheckTest, FindingsAreThePrintedFailLines) {
  const std::string dir = gesture::testing::TempDir("golden_check");
  EXPECT_TRUE(CheckFindings(RunCheck({.input = WriteReport(dir, "ok.json", ThreeGestures())})).empty());
  auto doc = ThreeGestures();
  doc["gestures"][1]["frame_stroke_ms"] = 740.0;  // 40 ms from the simulation's 700.0
  doc["gestures"][1]["frame_delta_ms"] = -260.0;
  doc["gestures"][2]["sim_stroke_ms"] = 1960.0;  // +40 ms against the golden
  doc["gestures"][2]["delta_ms"] = -40.0;
  doc["gestures"][2]["frame_stroke_ms"] = nullptr;
  doc["gestures"][2]["frame_delta_ms"] = nullptr;
  const CheckResult r = RunCheck({.input = WriteReport(dir, "t.json", doc),
                                  .band = report::RequiredBand::kTight,
                                  .golden = WriteReport(dir, "golden.json", ThreeGestures())});
  const std::vector<CheckFinding> findings = CheckFindings(r);
  // wave: lenient, its witnesses apart, its frame stroke moved against the golden; the third: its sim stroke moved
  ASSERT_EQ(findings.size(), 4u);
  EXPECT_EQ(findings[0].kind, "outside_band");
  EXPECT_EQ(findings[0].gesture, 1);
  EXPECT_EQ(findings[0].word, "wave");
  EXPECT_EQ(findings[0].word_index, 2);
  EXPECT_EQ(findings[0].clip, "joy_mid");
  EXPECT_EQ(findings[1].kind, "disagreement");
  EXPECT_EQ(findings[1].gesture, 1);
  EXPECT_EQ(findings[2].kind, "moved");
  EXPECT_EQ(findings[2].gesture, -1);
  EXPECT_EQ(findings[2].word, "wave");
  EXPECT_NE(findings[2].message.find("frame_stroke_ms moved +35.0 ms"), std::string::npos) << findings[2].message;
  EXPECT_EQ(findings[3].kind, "moved");
  EXPECT_EQ(findings[3].word_index, doc["gestures"][2]["word_index"].get<int>());
  EXPECT_NE(findings[3].message.find("sim_stroke_ms moved +40.0 ms"), std::string::npos) << findings[3].message;
  const std::string text = FormatCheck(r);
  std::string lines;
  for (const CheckFinding& f : findings) lines += "FAIL " + f.message + "\n";
  EXPECT_NE(text.find("\n" + lines), std::string::npos) << text;
}

TEST(CheckTest, TheVideoCheckIsPrintedAndAFailureFails) {
  const std::string dir = gesture::testing::TempDir("golden_check");
  auto doc = ThreeGestures();
  EXPECT_EQ(FormatVideo(report::TimingReportFromJson(doc, "t.json")), "") << "a --no-video render";
  doc["video"] = report::fixture::VideoSection();
  CheckResult r = RunCheck({.input = WriteReport(dir, "passed.json", doc)});
  EXPECT_TRUE(r.pass());
  std::string text = FormatCheck(r);
  EXPECT_NE(text.find("video: av offset +0.00 ms, audio lag +0.02 ms (correlation 0.998), 178 of 178 frames, 3 "
                      "stroke frames (worst diff 0.51, limit 3.00), 32 of 35 onsets: PASS\n"),
            std::string::npos)
      << text;
  EXPECT_TRUE(text.ends_with("result: PASS\n")) << text;

  doc["video"] = report::fixture::VideoSection(/*pass=*/false);
  doc["summary"]["pass"] = false;
  const std::string failed = WriteReport(dir, "failed.json", doc);
  r = RunCheck({.input = failed});
  EXPECT_FALSE(r.pass());
  EXPECT_TRUE(r.outside_band.empty()) << "every stroke is in the band";
  text = FormatCheck(r);
  EXPECT_NE(text.find("6 of 35 onsets: FAIL\n"), std::string::npos) << text;
  EXPECT_NE(text.find("FAIL video: audio lag +40.0 ms against speech.wav (cross-correlation, relative to the first "
                      "frame; limit 1.0 ms)\n"),
            std::string::npos)
      << text;
  EXPECT_TRUE(text.ends_with("result: FAIL (video check failed)\n")) << text;
  // Against a golden whose video passed, the failure is also the comparison's one finding, listed once.
  r = RunCheck({.input = failed, .golden = WriteReport(dir, "golden.json", ThreeGestures())});
  ASSERT_TRUE(r.comparison.has_value());
  EXPECT_EQ(r.comparison->findings.size(), 1u);
  text = FormatCheck(r);
  EXPECT_EQ(text.find("FAIL video: the delivered"), std::string::npos) << text;
  EXPECT_TRUE(text.ends_with("result: FAIL (video check failed, 1 golden findings)\n")) << text;
}

TEST(CheckTest, ErrorsOfTheReaderAndTheTolerance) {
  const std::string dir = gesture::testing::TempDir("golden_check");
  try {
    RunCheck({.input = dir});  // a folder without timing.json
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "report.read");
  }
  const std::string path = WriteReport(dir, "timing.json", ThreeGestures());
  try {
    RunCheck({.input = path, .golden = path, .tolerance_ms = -1.0});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "golden.params");
    EXPECT_EQ(e.where().field, "tolerance_ms");
  }
}

}  // namespace
}  // namespace gesture::golden
