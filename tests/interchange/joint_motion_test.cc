#include "interchange/joint_motion.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "support/error_id.h"

namespace gesture::interchange {
namespace {

using gesture::testing::ErrorId;
using gesture::testing::ErrorWhat;

std::vector<double> Column(const std::vector<std::vector<double>>& rows, size_t j) {
  std::vector<double> out;
  for (const auto& row : rows) out.push_back(row[j]);
  return out;
}

// fps 4 and sample times that are exact in binary, so the tie (a frame exactly between two samples) is a tie.
TEST(JointMotionTest, EachFrameTakesTheNearestSampleAndTheLaterOneOnATie) {
  const std::vector<double> t = {0.0, 0.125, 0.375, 0.5, 1.25};
  const std::vector<std::vector<double>> q = {{0}, {1}, {2}, {3}, {4}};
  const std::vector<std::vector<double>> v = {{0}, {10}, {20}, {30}, {40}};
  const JointMotion m = ResampleAtFps({"j"}, t, q, v, 4.0);
  EXPECT_EQ(m.fps, 4.0);
  EXPECT_EQ(m.joint_names, std::vector<std::string>{"j"});
  EXPECT_EQ(m.time_s, (std::vector<double>{0.0, 0.25, 0.5, 0.75, 1.0, 1.25}));
  // 0.25: 0.125 and 0.375 are equally near -> the later; 0.75: 0.5 is nearer than 1.25; 1.0: 1.25 is nearer
  EXPECT_EQ(Column(m.position, 0), (std::vector<double>{0, 2, 3, 3, 4, 4}));
  EXPECT_EQ(Column(m.velocity, 0), (std::vector<double>{0, 20, 30, 30, 40, 40}));
}

// The last frame is the one at or (within 1e-9 of a frame) just after the last sample.
TEST(JointMotionTest, FramesEndAtTheLastSample) {
  const auto frames = [](double last_t) {
    return ResampleAtFps({"j"}, {0.0, last_t}, {{0}, {1}}, {{0}, {0}}, 30.0).time_s.size();
  };
  EXPECT_EQ(frames(0.7), 22u);          // 0 .. 21/30
  EXPECT_EQ(frames(0.7 - 1e-12), 22u);  // a recording's clock a hair short of the frame still gets it
  EXPECT_EQ(frames(0.7 - 1e-6), 21u);
  const JointMotion one = ResampleAtFps({"j"}, {0.0}, {{5}}, {{0}}, 30.0);
  EXPECT_EQ(one.time_s, std::vector<double>{0.0});
  EXPECT_EQ(one.position, (std::vector<std::vector<double>>{{5}}));
}

// A recording that starts late: the frames before its first sample take that sample.
TEST(JointMotionTest, FramesBeforeTheFirstSampleTakeIt) {
  const JointMotion m = ResampleAtFps({"a", "b"}, {0.5, 1.25}, {{1, -1}, {2, -2}}, {{0, 0}, {0, 0}}, 4.0);
  ASSERT_EQ(m.time_s.size(), 6u);
  EXPECT_EQ(Column(m.position, 0), (std::vector<double>{1, 1, 1, 1, 2, 2}));
  EXPECT_EQ(Column(m.position, 1), (std::vector<double>{-1, -1, -1, -1, -2, -2}));
}

TEST(JointMotionTest, StreamingGivesTheFramesSoFar) {
  JointMotionResampler r({"j"}, 4.0);
  r.Add(0.0, {0}, {0});
  r.Add(0.5, {1}, {0});
  const JointMotion m = std::move(r).Finish();
  EXPECT_EQ(m.time_s, (std::vector<double>{0.0, 0.25, 0.5}));
  EXPECT_EQ(Column(m.position, 0), (std::vector<double>{0, 1, 1}));  // 0.25: a tie, the later sample
}

TEST(JointMotionTest, JointIndex) {
  JointMotion m;
  m.joint_names = {"neck_pitch", "neck_roll"};
  EXPECT_EQ(m.JointIndex("neck_roll"), 1);
  EXPECT_EQ(m.JointIndex("neck_pitch"), 0);
  EXPECT_EQ(m.JointIndex("base_yaw"), -1);
}

TEST(JointMotionTest, Errors) {
  const std::vector<std::vector<double>> row = {{0}};
  for (double fps : {0.0, -30.0, std::numeric_limits<double>::infinity(), std::nan("")}) {
    EXPECT_EQ(ErrorWhat([&] { ResampleAtFps({"j"}, {0.0}, row, row, fps); }),
              "[gesture.export.motion] fps: fps must be positive")
        << fps;
    EXPECT_EQ(ErrorWhat([&] { JointMotionResampler({"j"}, fps); }), "[gesture.export.motion] fps: fps must be positive")
        << fps;
  }
  const std::string rows = "[gesture.export.motion] a recording needs one position and velocity row per sample time";
  EXPECT_EQ(ErrorWhat([&] { ResampleAtFps({"j"}, {}, {}, {}, 30.0); }), rows);
  EXPECT_EQ(ErrorWhat([&] { ResampleAtFps({"j"}, {0.0, 0.1}, row, {{0}, {0}}, 30.0); }), rows);
  EXPECT_EQ(ErrorWhat([&] { ResampleAtFps({"j"}, {0.0, 0.1}, {{0}, {0}}, row, 30.0); }), rows);
  EXPECT_EQ(ErrorWhat([] { JointMotionResampler({"j"}, 30.0).Finish(); }), rows);

  JointMotionResampler r({"a", "b"}, 30.0);
  r.Add(0.0, {0, 0}, {0, 0});
  EXPECT_EQ(ErrorWhat([&] {
              r.Add(0.1, {0}, {0, 0});
            }),
            "[gesture.export.motion] sample 1 has 1 positions for 2 joints");
  EXPECT_EQ(ErrorId([&] { r.Add(0.1, {0, 0}, {0}); }), "export.motion");  // a velocity row short
}

}  // namespace
}  // namespace gesture::interchange
