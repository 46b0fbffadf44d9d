// The main job as one function, on the shipped robot and library with the lexical baseline.
#include "pipeline/render_job.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "animation/kinematics.h"
#include "core/error.h"
#include "core/file_util.h"
#include "core/paths.h"
#include "interchange/bvh.h"
#include "support/temp_dir.h"

namespace gesture::pipeline {
namespace {

namespace fs = std::filesystem;

RenderJob SmallJob(const std::string& out) {
  RenderJob job;
  job.text = "The huge wave crashed on the tiny boat near the harbour.";
  job.emotion = Emotion::kSurprise;
  job.model = "baseline";
  job.render.width = 160;
  job.render.height = 120;
  job.render.quality = render::Quality::kDraft;
  job.progress = false;
  job.output_dir = out;
  return job;
}

TEST(RenderJobTest, WritesTheWholeOutputSetAndOneStrokeFramePerGesture) {
  const std::string out = testing::TempDir("pipeline");
  const RenderOutputs result = RunRenderJob(SmallJob(out));
  for (const std::string& name : result.files) EXPECT_TRUE(fs::exists(out + "/" + name)) << name;
  for (const char* name : {"speech.wav", "words.json", "prediction.json", "timeline.json", "video.mp4", "timing.json",
                           "trajectory.csv", "review.html", "timeline.png"}) {
    EXPECT_NE(std::find(result.files.begin(), result.files.end(), name), result.files.end()) << name;
  }
  ASSERT_GT(result.report.gestures.size(), 0u);
  EXPECT_TRUE(result.report.summary.pass);
  // The synchrony scores of the speech against the simulated motion (informational; docs/timing-checks.md).
  ASSERT_TRUE(result.report.summary.sync.has_value());
  const report::SyncSummary& sync = *result.report.summary.sync;
  EXPECT_GT(sync.audio_onsets, 0);
  EXPECT_GT(sync.joints, 0);
  ASSERT_TRUE(sync.beat_consistency.has_value());
  EXPECT_GT(*sync.beat_consistency, 0.0);
  EXPECT_LE(*sync.beat_consistency, 1.0);
  ASSERT_TRUE(sync.beat_align.has_value());
  EXPECT_GE(*sync.beat_align, 0.0);
  EXPECT_LE(*sync.beat_align, 1.0);
  // Their chance level, defined as the scores are; and the beat layer's count (on by default), as the timeline
  // lists its beats.
  ASSERT_TRUE(sync.beat_consistency_control.has_value());
  EXPECT_GT(*sync.beat_consistency_control, 0.0);
  EXPECT_LE(*sync.beat_consistency_control, 1.0);
  ASSERT_TRUE(sync.beat_align_control.has_value());
  EXPECT_GE(*sync.beat_align_control, 0.0);
  EXPECT_LE(*sync.beat_align_control, 1.0);
  ASSERT_TRUE(sync.beats.has_value());
  EXPECT_EQ(*sync.beats, static_cast<int>(nlohmann::json::parse(ReadFile(out + "/timeline.json"))["beats"].size()));
  ASSERT_TRUE(sync.beats_per_second.has_value());
  EXPECT_GE(*sync.beats_per_second, 0.0);
  ASSERT_EQ(result.stroke_frames.size(), result.report.gestures.size());
  EXPECT_EQ(result.stroke_frames[0].width, 160);
  EXPECT_GT(result.frames, 30);
  EXPECT_EQ(result.library_name, "haru-basic");
  // The delivered video read back (docs/timing-checks.md, "Delivered video"), and written into timing.json.
  ASSERT_TRUE(result.report.video.has_value());
  const report::VideoCheck& video = *result.report.video;
  EXPECT_TRUE(video.pass) << (video.failures.empty() ? "" : video.failures[0]);
  EXPECT_EQ(video.frames, result.frames);
  EXPECT_EQ(video.expected_frames, result.frames);
  EXPECT_EQ(video.stroke_frames, static_cast<int>(result.report.gestures.size()));
  ASSERT_TRUE(video.audio_lag_ms.has_value());
  EXPECT_LT(std::abs(*video.audio_lag_ms), 1.0);
  const report::TimingReport written = report::ReadTimingReport(out + "/timing.json");
  ASSERT_TRUE(written.video.has_value());
  EXPECT_EQ(written.video->frames, result.frames);
}

// A job that does not keep the stroke frames still has them checked against the video: the meter keeps one
// thumbnail per gesture whenever there is a video.
TEST(RenderJobTest, TheVideoCheckComparesStrokeFramesTheJobDoesNotKeep) {
  const std::string out = testing::TempDir("pipeline");
  RenderJob job = SmallJob(out);
  job.keep_stroke_frames = false;
  const RenderOutputs result = RunRenderJob(job);
  EXPECT_TRUE(result.stroke_frames.empty());
  ASSERT_TRUE(result.report.video.has_value());
  EXPECT_EQ(result.report.video->stroke_frames, static_cast<int>(result.report.gestures.size()));
  EXPECT_TRUE(result.report.summary.pass);
}

TEST(RenderJobTest, PreparedInputsRenderTheSameWayTwice) {
  const std::string out = testing::TempDir("pipeline");
  RenderJob job = SmallJob(out + "/a");
  job.video = false;
  const PreparedInputs prepared = PrepareSpeechAndPrediction(job);
  const RenderOutputs a = RenderPrepared(job, prepared);
  job.output_dir = out + "/b";
  const RenderOutputs b = RenderPrepared(job, prepared);
  EXPECT_EQ(ReadFile(out + "/a/timing.json"), ReadFile(out + "/b/timing.json"));
  EXPECT_EQ(ReadFile(out + "/a/speech.wav"), ReadFile(out + "/b/speech.wav"));
  EXPECT_EQ(ReadFile(out + "/a/review.html"), ReadFile(out + "/b/review.html"));
  EXPECT_EQ(ReadFile(out + "/a/timeline.png"), ReadFile(out + "/b/timeline.png"));
  EXPECT_TRUE(a.stroke_frames.empty()) << "no frames without video";
  EXPECT_FALSE(a.report.video.has_value()) << "no video to check";
  EXPECT_FALSE(fs::exists(out + "/a/video.mp4"));
}

// A render that fails (here on the mapping) leaves the folder with the previous run's complete output set.
TEST(RenderJobTest, AFailedRerunLeavesThePreviousOutputsUntouched) {
  const std::string out = testing::TempDir("pipeline");
  RenderJob job = SmallJob(out);
  job.video = false;
  RunRenderJob(job);
  const std::string timing = ReadFile(out + "/timing.json"), words = ReadFile(out + "/words.json");
  WriteFileAtomic(out + "/broken_library.json", "{\"format\": \"gesture-library/1\"");
  job.text = "Something else entirely, said much later.";
  job.mapping = out + "/broken_library.json";
  EXPECT_THROW(RunRenderJob(job), Error);
  EXPECT_EQ(ReadFile(out + "/timing.json"), timing);
  EXPECT_EQ(ReadFile(out + "/words.json"), words) << "the failed run's words.json must not replace the old one";
  for (const auto& entry : fs::directory_iterator(out)) {
    EXPECT_EQ(entry.path().filename().string().rfind(".staging-", 0), std::string::npos) << entry.path();
  }
}

// trajectory.bvh and trajectory.json carry the motion of trajectory.csv at the video rate: a BVH parser round
// trip recovers every joint of every frame from the CSV's nearest sample.
TEST(RenderJobTest, BvhAndRosExportsMatchTheTrajectoryCsv) {
  const std::string out = testing::TempDir("pipeline");
  RenderJob job = SmallJob(out);
  job.video = false;
  RunRenderJob(job);
  // trajectory.csv: time_s, <joint>_pos..., <joint>_vel...
  std::istringstream csv(ReadFile(out + "/trajectory.csv"));
  std::string header;
  std::getline(csv, header);
  std::vector<std::string> columns;
  for (size_t a = 0, b; a < header.size(); a = b + 1) {
    b = header.find(',', a);
    if (b == std::string::npos) b = header.size();
    columns.push_back(header.substr(a, b - a));
  }
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(csv, line);) {
    std::vector<double> row;
    std::istringstream cells(line);
    for (std::string cell; std::getline(cells, cell, ',');) row.push_back(std::stod(cell));
    rows.push_back(row);
  }
  const auto kinematics = animation::LoadRobotKinematics(DataPath("robots/haru/haru.urdf"));
  const interchange::BvhDocument bvh = interchange::ParseBvh(ReadFile(out + "/trajectory.bvh"), "trajectory.bvh");
  const interchange::JointMotion motion = interchange::JointMotionFromBvh(kinematics, bvh);
  ASSERT_GT(motion.time_s.size(), 30u);
  EXPECT_NEAR(bvh.frame_time_s, 1.0 / 30.0, 1e-6);
  double largest_motion = 0.0;
  for (size_t f = 0; f < motion.time_s.size(); ++f) {
    size_t nearest = 0;
    for (size_t r = 0; r < rows.size(); ++r) {
      if (std::abs(rows[r][0] - motion.time_s[f]) < std::abs(rows[nearest][0] - motion.time_s[f])) nearest = r;
    }
    for (size_t j = 0; j < motion.joint_names.size(); ++j) {
      const auto column = std::find(columns.begin(), columns.end(), motion.joint_names[j] + "_pos");
      ASSERT_NE(column, columns.end()) << motion.joint_names[j];
      const double expected = rows[nearest][static_cast<size_t>(column - columns.begin())];
      EXPECT_NEAR(motion.position[f][j], expected, 2e-5) << motion.joint_names[j] << " frame " << f;
      largest_motion = std::max(largest_motion, std::abs(expected));
    }
  }
  EXPECT_GT(largest_motion, 0.05) << "the robot moved, so the comparison means something";

  const nlohmann::json ros = nlohmann::json::parse(ReadFile(out + "/trajectory.json"));
  EXPECT_EQ(ros["points"].size(), motion.time_s.size());
  EXPECT_EQ(ros["joint_names"].size(), motion.joint_names.size());
}

TEST(RenderJobTest, NeitherTextNorTimingsNamesTheTextField) {
  RenderJob job = SmallJob(testing::TempDir("pipeline"));
  job.text.clear();
  try {
    PrepareSpeechAndPrediction(job);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(std::string(e.what()),
              "[gesture.render.params] text: give a text to speak, or word timings (with an optional text to check "
              "them against)");
  }
}

// The largest |value| of a trajectory.csv column.
double ColumnMaxAbs(const std::string& csv_text, const std::string& column) {
  std::istringstream csv(csv_text);
  std::string header;
  std::getline(csv, header);
  std::istringstream names(header);
  int index = -1, k = 0;
  for (std::string name; std::getline(names, name, ','); ++k)
    if (name == column) index = k;
  EXPECT_GE(index, 0) << column;
  double largest = 0.0;
  for (std::string line; std::getline(csv, line);) {
    std::istringstream cells(line);
    std::string cell;
    for (int c = 0; c <= index && std::getline(cells, cell, ','); ++c) {
    }
    largest = std::max(largest, std::abs(std::stod(cell)));
  }
  return largest;
}

// A sentence without iconic gestures (its placements cleared): what moves the robot is the idle layer and the
// beat layer. With beats the anger style's joints nod on the speech's onsets and the render records them; with
// beats off the timeline has none, timing.json has no beat count, and the joints stay within the idle layer
// (breathing moves neck_pitch 0 to 0.02 rad and base_yaw not at all).
TEST(RenderJobTest, TheBeatLayerMovesAGestureFreeSentenceAndBeatsOffLeavesTheIdleLayer) {
  const std::string out = testing::TempDir("pipeline");
  RenderJob job = SmallJob(out + "/on");
  job.video = false;
  job.emotion = Emotion::kAnger;
  PreparedInputs prepared = PrepareSpeechAndPrediction(job);
  for (WordPrediction& p : prepared.predictions) p.placement = false;
  const RenderOutputs on = RenderPrepared(job, prepared);
  EXPECT_TRUE(on.report.gestures.empty());
  const nlohmann::json timeline = nlohmann::json::parse(ReadFile(out + "/on/timeline.json"));
  EXPECT_TRUE(timeline["gestures"].empty());
  ASSERT_FALSE(timeline["beats"].empty());
  ASSERT_TRUE(timeline["beat_layer"].is_object());
  EXPECT_GT(timeline["beat_layer"]["lag_ms"].get<double>(), 0.0) << "lag compensation measured the beat lag";
  ASSERT_TRUE(on.report.summary.sync.has_value());
  ASSERT_TRUE(on.report.summary.sync->beats.has_value());
  EXPECT_EQ(*on.report.summary.sync->beats, static_cast<int>(timeline["beats"].size()));
  const nlohmann::json timing_on = nlohmann::json::parse(ReadFile(out + "/on/timing.json"));
  EXPECT_EQ(timing_on["summary"]["beats"], timeline["beats"].size());
  EXPECT_GT(timing_on["summary"]["beats_per_second"].get<double>(), 0.0);
  const std::string csv_on = ReadFile(out + "/on/trajectory.csv");
  EXPECT_GT(ColumnMaxAbs(csv_on, "neck_pitch_pos"), 0.04);
  EXPECT_GT(ColumnMaxAbs(csv_on, "base_yaw_pos"), 0.01);

  job.beats = false;
  job.output_dir = out + "/off";
  const RenderOutputs off = RenderPrepared(job, prepared);
  const nlohmann::json timeline_off = nlohmann::json::parse(ReadFile(out + "/off/timeline.json"));
  EXPECT_TRUE(timeline_off["beats"].is_array());
  EXPECT_TRUE(timeline_off["beats"].empty());
  EXPECT_TRUE(timeline_off["beat_layer"].is_null());
  ASSERT_TRUE(off.report.summary.sync.has_value());
  EXPECT_FALSE(off.report.summary.sync->beats.has_value());
  const nlohmann::json timing_off = nlohmann::json::parse(ReadFile(out + "/off/timing.json"));
  EXPECT_FALSE(timing_off["summary"].contains("beats"));
  EXPECT_FALSE(timing_off["summary"].contains("beats_per_second"));
  const std::string csv_off = ReadFile(out + "/off/trajectory.csv");
  EXPECT_LE(ColumnMaxAbs(csv_off, "neck_pitch_pos"), 0.021);
  EXPECT_LE(ColumnMaxAbs(csv_off, "base_yaw_pos"), 0.001);
}

}  // namespace
}  // namespace gesture::pipeline
