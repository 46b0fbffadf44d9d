#include "sim/pose_sequence.h"

#include <gtest/gtest.h>

#include "core/error.h"

namespace gesture::sim {
namespace {

const std::string kFixture = std::string(GESTURE_TEST_DATA) + "/sim/two_joint.xml";

std::string ErrorId(const std::string& json, const SimModel& model, std::string* field = nullptr) {
  try {
    PoseSequence::Parse(json, "poses.json", model);
  } catch (const Error& e) {
    if (field != nullptr) *field = e.where().field;
    return e.id();
  }
  return "no error";
}

TEST(PoseSequenceTest, InterpolatesLinearlyAndCarriesUnnamedJoints) {
  const SimModel model = SimModel::Load(kFixture);
  const auto seq = PoseSequence::Parse(
      R"({"keyframes": [{"time_s": 0, "targets": {"hinge": 0.0}},
                         {"time_s": 1, "targets": {"hinge": 1.0, "slide": 0.02}},
                         {"time_s": 2, "targets": {"slide": 0.0}}]})",
      "poses.json", model);
  EXPECT_DOUBLE_EQ(seq.duration_s(), 2.0);
  std::vector<double> t;
  seq.TargetsAt(0.25, t);
  EXPECT_DOUBLE_EQ(t[0], 0.25);
  EXPECT_DOUBLE_EQ(t[1], 0.005);
  seq.TargetsAt(1.5, t);
  EXPECT_DOUBLE_EQ(t[0], 1.0);  // hinge held
  EXPECT_DOUBLE_EQ(t[1], 0.01);
  seq.TargetsAt(5.0, t);
  EXPECT_DOUBLE_EQ(t[1], 0.0);
}

TEST(PoseSequenceTest, ErrorsNameTheField) {
  const SimModel model = SimModel::Load(kFixture);
  std::string field;
  EXPECT_EQ(ErrorId("{", model), "pose.parse");
  EXPECT_EQ(ErrorId(R"({"keyframes": []})", model), "pose.field");
  EXPECT_EQ(ErrorId(R"({"keyframes": [{"time_s": 1}, {"time_s": 0.5}]})", model, &field), "pose.order");
  EXPECT_EQ(field, "keyframes[1].time_s");
  EXPECT_EQ(ErrorId(R"({"keyframes": [{"time_s": 0, "targets": {"elbow": 0}}]})", model, &field), "pose.unknown_joint");
  EXPECT_EQ(field, "keyframes[0].targets.elbow");
  EXPECT_EQ(ErrorId(R"({"keyframes": [{"time_s": 0, "targets": {"hinge": 3}}]})", model), "pose.range");
  EXPECT_EQ(ErrorId(R"({"keyframes": [{"time_s": 0, "targets": {"hinge": "x"}}]})", model), "pose.field");
  EXPECT_EQ(ErrorId(R"({"keyframes": [{"time_s": 2}], "duration_s": 1})", model), "pose.field");
}

TEST(PoseSequenceTest, ParseErrorCarriesLine) {
  const SimModel model = SimModel::Load(kFixture);
  try {
    PoseSequence::Parse("{\n\"keyframes\": [\n,]}", "poses.json", model);
    FAIL();
  } catch (const Error& e) {
    EXPECT_EQ(e.where().line, 3);
  }
}

// Issue 10: a duration_s of 1e9 rendered until killed and 1e308 gave a video with no streams; the longest
// sequence is now 10 minutes (kMaxPoseDurationS), checked where the file is parsed.
TEST(PoseSequenceTest, DurationsPastTheDocumentedMaximumAreRefused) {
  const SimModel model = SimModel::Load(kFixture);
  auto what = [&](const std::string& json) {
    try {
      PoseSequence::Parse(json, "poses.json", model);
    } catch (const Error& e) {
      return std::string(e.what());
    } catch (const std::exception& e) {
      return std::string("(not a gesture::Error) ") + e.what();
    }
    return std::string("no error");
  };
  EXPECT_DOUBLE_EQ(PoseSequence::Parse(R"({"keyframes": [{"time_s": 0}], "duration_s": 600})", "p", model).duration_s(),
                   600);
  EXPECT_EQ(what(R"({"keyframes": [{"time_s": 0}], "duration_s": 1e9})"),
            "[gesture.pose.duration] poses.json: duration_s: duration_s 1e+09 s is past the longest sequence, 600 s "
            "(10 minutes)");
  EXPECT_EQ(what(R"({"keyframes": [{"time_s": 0}], "duration_s": 1e308})"),
            "[gesture.pose.duration] poses.json: duration_s: duration_s 1e+308 s is past the longest sequence, 600 s "
            "(10 minutes)");
  EXPECT_EQ(what(R"({"keyframes": [{"time_s": 0}, {"time_s": 700}]})"),
            "[gesture.pose.duration] poses.json: keyframes[1].time_s: keyframe time 700 s is past the longest "
            "sequence, 600 s");
  EXPECT_EQ(what(R"({"keyframes": [{"time_s": 0}], "duration_s": "long"})"),
            "[gesture.pose.field] poses.json: duration_s: expected a number, got string");
  EXPECT_EQ(what("{\"keyframes\": [{\"time_s\": 0}],\n \"duration_s\": 1e999}"),
            "[gesture.pose.parse] poses.json:2:16: number 1e999 is out of range (it does not fit a double)");
}

}  // namespace
}  // namespace gesture::sim
