#include "check/stroke_meter.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>

#include "core/error.h"
#include "render/renderer.h"

namespace gesture::check {
namespace {

const std::string kHaru = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/scene.xml";

double Nod(double t_ms, const report::PlannedStroke& p, double amplitude = 0.3) {
  const double half = p.planned_stroke_ms - p.start_ms;
  const double x = (t_ms - p.planned_stroke_ms) / half;
  return std::abs(x) < 1.0 ? amplitude * 0.5 * (1.0 + std::cos(M_PI * x)) : 0.0;
}

report::PlannedStroke Gesture(std::string word, std::string joint, int direction, double start_ms, double stroke_ms,
                              double end_ms) {
  return {.word = std::move(word),
          .word_onset_ms = stroke_ms + 80,
          .clip = "nod",
          .stroke_joint = std::move(joint),
          .stroke_direction = direction,
          .start_ms = start_ms,
          .planned_stroke_ms = stroke_ms,
          .end_ms = end_ms};
}

// Rendered and segmented by the real renderer: a neck nod while the base turns and the head rolls, each peaking
// at another time, then a base turn with a nod under it. The pixel witness times each stroke joint's own peak:
// within one frame period of the simulation's. The kept stroke
// frames are the thumbnails nearest the measured frame strokes.
TEST(StrokeMeterTest, TimesTheStrokeJointFromLabelImagesWithinAFrame) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  const size_t pitch = static_cast<size_t>(model.JointIndex("neck_pitch"));
  const size_t yaw = static_cast<size_t>(model.JointIndex("base_yaw"));
  const size_t roll = static_cast<size_t>(model.JointIndex("neck_roll"));
  const std::vector<report::PlannedStroke> planned = {Gesture("nod", "neck_pitch", 1, 200, 520, 900),
                                                      Gesture("turn", "base_yaw", -1, 1100, 1420, 1800),
                                                      Gesture("roll", "neck_roll", 1, 1250, 1600, 1950)};
  const report::PlannedStroke sway = Gesture("sway", "base_yaw", 1, 250, 700, 1100);
  const report::PlannedStroke tilt = Gesture("tilt", "neck_roll", 1, 100, 350, 700);
  const report::PlannedStroke dip = Gesture("dip", "neck_pitch", 1, 1000, 1300, 1600);
  const double fps = 30.0;
  render::Renderer renderer(model, {.width = 160, .height = 120, .camera = "three_quarter"});
  auto witness = std::make_shared<const PixelWitness>(
      CalibratePixelWitness(model, {}, [&](sim::SimState& s) { return renderer.RenderLabels(s, 1); }));
  StrokeMeter meter(planned, model, {.pixel_witness = witness, .thumbnail_factor = 2, .keep_stroke_frames = true});
  const render::PlaybackResult playback = render::Play(
      model, {.duration_s = 2.0, .fps = fps, .thumbnail_factor = 2, .label_factor = 1, .renderer = &renderer},
      renderer.params(),
      [&](double t, render::MotionCommand& command) {
        const double ms = t * 1000.0;
        command.targets[pitch] = Nod(ms, planned[0]) + Nod(ms, dip, 0.15);
        command.targets[yaw] = Nod(ms, sway, 0.15) - Nod(ms, planned[1], 0.3);
        command.targets[roll] = Nod(ms, tilt, 0.1) + Nod(ms, planned[2], 0.15);
      },
      {&meter});
  const report::TimingReport report = meter.Report(fps);
  ASSERT_EQ(report.gestures.size(), planned.size());
  // Only the frames of the windows (and the rest frame) were segmented and measured.
  EXPECT_LT(meter.frame_times_s().size(), playback.frame_times_s.size());
  EXPECT_EQ(meter.frame_times_s().front(), 0.0);
  for (const double t : meter.frame_times_s()) {
    EXPECT_TRUE(std::find(playback.frame_times_s.begin(), playback.frame_times_s.end(), t) !=
                playback.frame_times_s.end())
        << t;
  }
  for (size_t i = 0; i < report.gestures.size(); ++i) {
    const report::MeasuredStroke& m = report.gestures[i];
    ASSERT_TRUE(m.frame_stroke_ms.has_value()) << m.planned.word << ": " << m.frame_reason;
    EXPECT_LE(std::abs(*m.frame_stroke_ms - m.sim_stroke_ms), 1000.0 / fps) << m.planned.word;
    // The pipeline's pick: the frame nearest the measured stroke, the earlier only when strictly nearer.
    const double t = *m.frame_stroke_ms / 1000.0;
    const auto& times = playback.frame_times_s;
    size_t f = static_cast<size_t>(std::lower_bound(times.begin(), times.end(), t) - times.begin());
    if (f == times.size()) --f;
    if (f > 0 && t - times[f - 1] < times[f] - t) --f;
    ASSERT_NE(meter.stroke_frame(i), nullptr) << i;
    EXPECT_EQ(meter.stroke_frame_time_s(i), times[f]) << i;
    EXPECT_EQ(meter.stroke_frame(i)->rgb, playback.thumbnails[f].rgb) << i;
  }
  EXPECT_EQ(report.summary.frames_unmeasured, 0);
  ASSERT_TRUE(report.summary.max_sim_frame_disagreement_ms.has_value());
  EXPECT_LE(*report.summary.max_sim_frame_disagreement_ms, 1000.0 / fps);
  // The estimate follows the joint: at the nod's measured stroke it is near the simulated amplitude.
  const std::vector<double>& nod = meter.frame_estimate(0);
  EXPECT_NEAR(*std::max_element(nod.begin(), nod.end()), 0.3, 0.1);
}

// A label "renderer" without GL for the bookkeeping tests: the head as a block that moves right with neck_pitch
// (one pixel per 0.02 rad) and vanishes beyond 0.25 rad; nothing else is drawn.
image::LabelImage BlockLabels(const sim::SimModel& model, sim::SimState& state) {
  image::LabelImage labels(48, 8);
  // The label of a geom of the head (labels are geom id + 1).
  const auto& bodies = model.bodies();
  const int body = static_cast<int>(
      std::find_if(bodies.begin(), bodies.end(), [](const sim::Body& b) { return b.name == "head_link"; }) -
      bodies.begin());
  const auto& geoms = model.geom_bodies();
  const auto head = static_cast<uint16_t>(std::find(geoms.begin(), geoms.end(), body) - geoms.begin() + 1);
  const double q = state.JointPosition("neck_pitch");
  if (q > 0.25) return labels;
  const double left = 10.0 + q / 0.02;
  for (int y = 2; y < 6; ++y) {
    for (int x = 0; x < labels.width; ++x) {
      // Coverage as the nearest pixel centre: a block 6 px wide starting at `left`.
      if (x + 0.5 >= left && x + 0.5 < left + 6.0) labels.labels[static_cast<size_t>(y * labels.width + x)] = head;
    }
  }
  return labels;
}

// Feeds the meter `seconds` of frames of neck_pitch = pitch(t), posed kinematically and labelled by BlockLabels,
// then plays the simulation (frames and simulation are measured independently; OnEnd comes last).
void FeedFrames(StrokeMeter& meter, const sim::SimModel& model, double seconds, double fps,
                const std::function<double(double)>& pitch, size_t* peak_held = nullptr) {
  sim::SimState state(model);
  state.ResetToKeyframe("home");
  for (long k = 0; k < std::lround(seconds * fps); ++k) {
    const double t = static_cast<double>(k) / fps;
    state.SetJointPosition("neck_pitch", pitch(t));
    meter.OnLabels(t, BlockLabels(model, state));
    image::Image frame(16, 8);
    std::fill(frame.rgb.begin(), frame.rgb.end(), static_cast<uint8_t>(k % 256));
    meter.OnFrame(t, frame);
    if (peak_held) *peak_held = std::max(*peak_held, meter.held_thumbnails());
  }
  render::Play(model, {.duration_s = seconds, .render = false}, {}, [](double, render::MotionCommand&) {}, {&meter});
}

std::shared_ptr<const PixelWitness> BlockWitness(const sim::SimModel& model) {
  return std::make_shared<const PixelWitness>(
      CalibratePixelWitness(model, {}, [&](sim::SimState& s) { return BlockLabels(model, s); }));
}

// The meter holds a bounded number of thumbnails however many frames it sees: those of the open windows' span
// and one per gesture, never one per frame (the memory that grew 1.7 MB per second of speech).
TEST(StrokeMeterTest, KeptThumbnailsDoNotGrowWithTheNumberOfFrames) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  const auto witness = BlockWitness(model);
  auto peak_held = [&](double seconds, bool keep_stroke_frames, size_t* gestures) {
    std::vector<report::PlannedStroke> planned;
    for (double s = 0.5; s + 0.6 < seconds; s += 0.7) {  // one gesture every 0.7 s, windows 0.55 s long
      planned.push_back(Gesture("w", "neck_pitch", 1, 1000 * s, 1000 * (s + 0.3), 1000 * (s + 0.6)));
    }
    *gestures = planned.size();
    StrokeMeter meter(planned, model, {.pixel_witness = witness, .keep_stroke_frames = keep_stroke_frames});
    size_t peak = 0;
    FeedFrames(
        meter, model, seconds, 30.0, [](double t) { return 0.1 * std::sin(2.0 * M_PI * t / 0.7); }, &peak);
    return std::make_pair(peak, meter.held_thumbnails());
  };
  size_t short_gestures = 0, long_gestures = 0;
  const auto [short_peak, short_end] = peak_held(10.0, true, &short_gestures);
  const auto [long_peak, long_end] = peak_held(300.0, true, &long_gestures);
  EXPECT_GT(long_gestures, 25 * short_gestures / 2);
  // Kept stroke frames are one per gesture, not one per frame.
  EXPECT_EQ(long_end, long_gestures);
  EXPECT_LE(long_peak - long_gestures, 20u);  // a 0.55 s window holds 17 frames at 30 fps
  EXPECT_LE(short_peak - short_gestures, 20u);
  size_t none = 0;
  EXPECT_EQ(peak_held(30.0, false, &none).second, 0u);
}

// Where the frames cannot time a stroke, its frame stroke is null with the reason, and the summary counts it.
TEST(StrokeMeterTest, SaysWhyAFrameStrokeIsMissing) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  const std::vector<report::PlannedStroke> planned = {
      Gesture("seen", "neck_pitch", 1, 100, 400, 700),       // peaks at 0.15 rad: timed
      Gesture("hidden", "neck_pitch", 1, 800, 1100, 1400),   // peaks at 0.3 rad, where the block vanishes
      Gesture("faint", "neck_pitch", 1, 1500, 1800, 2100),   // 0.002 rad: a tenth of a pixel
      Gesture("unseen", "left_eye_roll", 1, 100, 400, 700),  // BlockLabels never moves with it
      Gesture("between", "neck_pitch", 1, 2205, 2210, 2215)  // no frame inside [2205, 2215] ms at 30 fps
  };
  StrokeMeter meter(planned, model, {.pixel_witness = BlockWitness(model)});
  FeedFrames(meter, model, 2.5, 30.0, [&](double t) {
    const double ms = t * 1000.0;
    return Nod(ms, planned[0], 0.15) + Nod(ms, planned[1], 0.3) + Nod(ms, planned[2], 0.002);
  });
  const report::TimingReport report = meter.Report(30.0);
  ASSERT_EQ(report.gestures.size(), 5u);
  ASSERT_TRUE(report.gestures[0].frame_stroke_ms.has_value());
  // The commanded nod arrives within 10% of its peak 61 ms before it (cos(pi x) = 0.8 for a 300 ms half-width);
  // BlockLabels moves a pixel per 0.02 rad, so the frames place it within a frame of that.
  EXPECT_NEAR(*report.gestures[0].frame_stroke_ms, 400.0 - 300.0 * std::acos(0.8) / M_PI, 1000.0 / 30.0);
  EXPECT_EQ(report.gestures[1].frame_reason, report::kFrameReasonOccluded);
  EXPECT_EQ(report.gestures[2].frame_reason, report::kFrameReasonBelowResolution);
  EXPECT_EQ(report.gestures[3].frame_reason, report::kFrameReasonNotVisible);
  EXPECT_EQ(report.gestures[4].frame_reason, report::kFrameReasonNoFrame);
  for (size_t i = 1; i < 5; ++i) EXPECT_FALSE(report.gestures[i].frame_stroke_ms.has_value()) << i;
  EXPECT_EQ(report.summary.frames_unmeasured, 4);
  const nlohmann::json json = report::TimingReportToJson(report);
  EXPECT_TRUE(json["gestures"][1]["frame_stroke_ms"].is_null());
  EXPECT_EQ(json["gestures"][1]["frame_reason"], "occluded");
  EXPECT_FALSE(json["gestures"][0].contains("frame_reason"));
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
