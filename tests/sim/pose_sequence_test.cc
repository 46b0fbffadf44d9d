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
  EXPECT_EQ(ErrorId(R"({"keyframes": [{"time_s": 0, "targets": {"elbow": 0}}]})", model, &field),
            "pose.unknown_joint");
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

}  // namespace
}  // namespace gesture::sim
