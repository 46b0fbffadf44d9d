#include "check/measure.h"

#include <gtest/gtest.h>

#include <cmath>

namespace gesture::check {
namespace {

const std::string kHaru = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/scene.xml";

// A raised-cosine nod of neck_pitch centred on the planned stroke, played on the real robot: the simulated
// stroke lags the command by the actuator's tracking delay. The kept trajectory gives no frame strokes (the
// frames are measured as they are rendered, stroke_meter_test), and says so.
TEST(MeasureTest, MeasuresSimulatedStrokes) {
  const sim::SimModel model = sim::SimModel::Load(kHaru);
  const int neck = model.JointIndex("neck_pitch");
  const std::vector<report::PlannedStroke> planned = {{.word = "big",
                                                       .word_index = 2,
                                                       .word_onset_ms = 600,
                                                       .clip = "nod",
                                                       .stroke_joint = "neck_pitch",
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
                                                       .end_ms = 1800}};
  auto nod = [](double t_ms, const report::PlannedStroke& p) {
    const double half = p.planned_stroke_ms - p.start_ms;
    const double x = (t_ms - p.planned_stroke_ms) / half;
    return std::abs(x) < 1.0 ? 0.3 * 0.5 * (1.0 + std::cos(M_PI * x)) : 0.0;
  };
  const double fps = 30.0;
  const render::PlaybackResult playback = render::Play(
      model, {.duration_s = 2.0, .fps = fps, .render = false}, {}, [&](double t, render::MotionCommand& command) {
        command.targets[static_cast<size_t>(neck)] = nod(t * 1000.0, planned[0]) + nod(t * 1000.0, planned[1]);
      });
  const report::TimingReport report = MeasureTimings(planned, playback, fps);
  ASSERT_EQ(report.gestures.size(), 2u);
  for (const report::MeasuredStroke& m : report.gestures) {
    const double lag = m.sim_stroke_ms - m.planned.planned_stroke_ms;
    EXPECT_GE(lag, 0.0) << m.planned.word;
    EXPECT_LT(lag, 120.0) << m.planned.word;
    EXPECT_FALSE(m.frame_stroke_ms.has_value());
    EXPECT_EQ(m.frame_reason, report::kFrameReasonNoVideo);
    EXPECT_DOUBLE_EQ(m.delta_ms, m.sim_stroke_ms - m.planned.word_onset_ms);
  }
  EXPECT_EQ(report.gestures[0].band, report::Band::kTight);  // ~ -80 + lag
  EXPECT_EQ(report.gestures[1].band, report::Band::kMiss);   // stroke ~720 ms after its word
  EXPECT_EQ(report.summary.tight, 1);
  EXPECT_EQ(report.summary.miss, 1);
  EXPECT_FALSE(report.summary.pass);

  const nlohmann::json json = report::TimingReportToJson(report);
  ASSERT_EQ(json["gestures"].size(), 2u);
  for (const char* key :
       {"word", "word_index", "word_onset_ms", "clip", "planned_stroke_ms", "sim_stroke_ms", "delta_ms", "band"}) {
    EXPECT_TRUE(json["gestures"][0].contains(key)) << key;
  }
  EXPECT_EQ(json["gestures"][1]["band"], "miss");
  EXPECT_EQ(json["summary"]["gestures"], 2);
  EXPECT_EQ(json["gestures"][0]["frame_reason"], "no_video");
  EXPECT_EQ(json["summary"]["frames_unmeasured"], 0);  // only gestures whose frames were rendered count
}

}  // namespace
}  // namespace gesture::check
