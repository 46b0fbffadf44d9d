#include "check/stroke_meter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace gesture::check {
namespace {

const std::string kHaru = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/scene.xml";

double Nod(double t_ms, const report::PlannedStroke& p) {
  const double half = p.planned_stroke_ms - p.start_ms;
  const double x = (t_ms - p.planned_stroke_ms) / half;
  return std::abs(x) < 1.0 ? 0.3 * 0.5 * (1.0 + std::cos(M_PI * x)) : 0.0;
}

// Measured while playing, the report is the one MeasureTimings gives on the kept trajectory and thumbnails, to
// the last bit, and the kept stroke frames are the thumbnails nearest the measured frame strokes.
TEST(StrokeMeterTest, MatchesTheMeasurementOnKeptFramesAndTrajectory) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  const int neck = model.JointIndex("neck_pitch");
  const std::vector<report::PlannedStroke> planned = {{.word = "big",
                                                       .word_index = 2,
                                                       .word_onset_ms = 600,
                                                       .clip = "nod",
                                                       .stroke_joint = "neck_pitch",
                                                       .stroke_direction = 1,
                                                       .start_ms = 200,
                                                       .planned_stroke_ms = 520,
                                                       .end_ms = 900},
                                                      {.word = "late",
                                                       .word_index = 5,
                                                       .word_onset_ms = 700,
                                                       .clip = "nod",
                                                       .stroke_joint = "neck_pitch",
                                                       .start_ms = 1100,
                                                       .planned_stroke_ms = 1420,
                                                       .end_ms = 1800},
                                                      {.word = "overlap",
                                                       .word_index = 6,
                                                       .word_onset_ms = 1500,
                                                       .clip = "nod",
                                                       .stroke_joint = "neck_pitch",
                                                       .start_ms = 1300,
                                                       .planned_stroke_ms = 1480,
                                                       .end_ms = 1900}};
  const double fps = 30.0;
  StrokeMeter meter(planned, model, {.thumbnail_factor = 2, .keep_stroke_frames = true});
  const render::PlaybackResult playback = render::Play(
      model, {.duration_s = 2.0, .fps = fps, .thumbnail_factor = 2}, {.width = 160, .height = 120, .camera = "front"},
      [&](double t, render::MotionCommand& command) {
        command.targets[static_cast<size_t>(neck)] = Nod(t * 1000.0, planned[0]) + Nod(t * 1000.0, planned[1]);
      },
      {&meter});
  const report::TimingReport kept = MeasureTimings(planned, playback, fps);
  const report::TimingReport streamed = meter.Report(fps);
  EXPECT_EQ(report::TimingReportToJson(streamed).dump(), report::TimingReportToJson(kept).dump());
  ASSERT_EQ(streamed.gestures.size(), kept.gestures.size());
  for (size_t i = 0; i < kept.gestures.size(); ++i) {
    EXPECT_EQ(streamed.gestures[i].sim_stroke_ms, kept.gestures[i].sim_stroke_ms) << i;
    ASSERT_TRUE(streamed.gestures[i].frame_stroke_ms && kept.gestures[i].frame_stroke_ms);
    EXPECT_EQ(*streamed.gestures[i].frame_stroke_ms, *kept.gestures[i].frame_stroke_ms) << i;
    // The pipeline's pick: the frame nearest the measured stroke, the earlier only when strictly nearer.
    const double t = *kept.gestures[i].frame_stroke_ms / 1000.0;
    const auto& times = playback.frame_times_s;
    size_t f = static_cast<size_t>(std::lower_bound(times.begin(), times.end(), t) - times.begin());
    if (f == times.size()) --f;
    if (f > 0 && t - times[f - 1] < times[f] - t) --f;
    ASSERT_NE(meter.stroke_frame(i), nullptr) << i;
    EXPECT_EQ(meter.stroke_frame_time_s(i), times[f]) << i;
    EXPECT_EQ(meter.stroke_frame(i)->rgb, playback.thumbnails[f].rgb) << i;
  }
  EXPECT_EQ(meter.rest_difference().size(), playback.thumbnails.size());
}

// The meter holds a bounded number of thumbnails however many frames it sees: the rest frame, the previous one
// and three per open window, never one per frame (the memory that grew 1.7 MB per second of speech).
TEST(StrokeMeterTest, KeptThumbnailsDoNotGrowWithTheNumberOfFrames) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  auto peak_held = [&](double seconds, bool keep_stroke_frames, size_t* gestures) {
    std::vector<report::PlannedStroke> planned;
    for (double s = 0.5; s + 0.6 < seconds; s += 0.7) {  // one gesture every 0.7 s, windows 0.55 s long
      planned.push_back({.word = "w",
                         .clip = "nod",
                         .stroke_joint = "neck_pitch",
                         .start_ms = 1000 * s,
                         .planned_stroke_ms = 1000 * (s + 0.3),
                         .end_ms = 1000 * (s + 0.6)});
    }
    *gestures = planned.size();
    StrokeMeter meter(planned, model, {.thumbnail_factor = 2, .keep_stroke_frames = keep_stroke_frames});
    size_t peak = 0;
    const double fps = 30.0;
    for (long k = 0; k < std::lround(seconds * fps); ++k) {
      const double t = static_cast<double>(k) / fps;
      image::Image frame(16, 8);
      const auto level = static_cast<uint8_t>(127.0 + 120.0 * std::sin(2.0 * M_PI * t / 0.7));
      std::fill(frame.rgb.begin(), frame.rgb.end(), level);
      meter.OnFrame(t, frame);
      peak = std::max(peak, meter.held_thumbnails());
    }
    meter.OnEnd();
    return std::make_pair(peak, meter.held_thumbnails());
  };
  size_t short_gestures = 0, long_gestures = 0;
  const auto [short_peak, short_end] = peak_held(10.0, false, &short_gestures);
  const auto [long_peak, long_end] = peak_held(600.0, false, &long_gestures);
  EXPECT_GT(long_gestures, 50 * short_gestures / 2);
  EXPECT_LE(long_peak, 2u + 3u * 2u);  // at most two windows open at once here
  EXPECT_EQ(long_peak, short_peak);
  EXPECT_EQ(long_end, 1u);  // the rest frame
  // Kept stroke frames are one per gesture, not one per frame.
  size_t gestures = 0;
  const auto [kept_peak, kept_end] = peak_held(60.0, true, &gestures);
  EXPECT_EQ(kept_end, gestures + 1);
  EXPECT_LE(kept_peak, gestures + 1 + 2 + 3 * 2);
}

TEST(StrokeMeterTest, RejectsUnknownStrokeJointsBeforePlaying) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  try {
    StrokeMeter meter({{.word = "w", .clip = "wave", .stroke_joint = "left_elbow"}}, model);
    FAIL() << "expected check.stroke_joint";
  } catch (const Error& e) {
    EXPECT_EQ(e.id(), "check.stroke_joint");
  }
}

// A window that no sample falls into is the same error as the kept measurement's.
TEST(StrokeMeterTest, EmptyWindowIsAnError) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  StrokeMeter meter({{.word = "w",
                      .clip = "nod",
                      .stroke_joint = "neck_pitch",
                      .start_ms = 5000,
                      .planned_stroke_ms = 5300,
                      .end_ms = 5600}},
                    model);
  render::Play(model, {.duration_s = 0.2, .render = false}, {}, [](double, render::MotionCommand&) {}, {&meter});
  EXPECT_THROW(meter.Report(30.0), Error);
}

}  // namespace
}  // namespace gesture::check
