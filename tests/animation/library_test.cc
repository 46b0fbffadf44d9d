#include "animation/library.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <set>

#include "animation/validate.h"
#include "core/file_util.h"

namespace gesture::animation {
namespace {

using nlohmann::json;
namespace fs = std::filesystem;

const std::string kFixture = std::string(GESTURE_TEST_DATA) + "/animation/robot.urdf";
const std::string kShippedIndex = std::string(GESTURE_SOURCE_ROOT) + "/animations/library.json";
const std::string kShippedRobot = std::string(GESTURE_SOURCE_ROOT) + "/robots/haru/haru.urdf";

class ShippedLibraryTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { library_ = new Library(LoadLibrary(kShippedIndex, LoadRobotLimits(kFixture))); }
  static void TearDownTestSuite() { delete library_; }
  static Library* library_;
};
Library* ShippedLibraryTest::library_ = nullptr;

TEST_F(ShippedLibraryTest, HasEveryEmotionTimesThreeBinsPlusIdle) {
  const Library& lib = *library_;
  ASSERT_EQ(lib.bins().size(), 3u);
  EXPECT_EQ(lib.bins()[0].name, "low");
  EXPECT_EQ(lib.all_clips().size(), 25u);
  ASSERT_TRUE(lib.idle());
  EXPECT_TRUE(lib.idle()->loop());
  for (Emotion e : kAllEmotions)
    for (const auto& bin : lib.bins()) {
      const auto& clips = lib.ClipsFor(e, bin.name);
      ASSERT_EQ(clips.size(), 1u);
      EXPECT_EQ(clips[0]->name(), std::string(EmotionName(e)) + "_" + bin.name);
    }
}

TEST_F(ShippedLibraryTest, EveryClipPassesValidationAgainstTheShippedRobot) {
  if (!fs::exists(kShippedRobot)) GTEST_SKIP() << "robots/haru/haru.urdf not present";
  RobotLimits robot = LoadRobotLimits(kShippedRobot);
  for (const auto& clip : library_->all_clips()) {
    auto issues = ValidateClip(*clip, robot);
    EXPECT_TRUE(issues.empty()) << clip->name() << ": " << issues.front().what();
  }
  EXPECT_TRUE(LintLibrary(kShippedIndex, robot).issues.empty());
}

TEST_F(ShippedLibraryTest, BinsMapIntensities) {
  const Library& lib = *library_;
  EXPECT_EQ(lib.BinFor(0.0).name, "low");
  EXPECT_EQ(lib.BinFor(0.399).name, "low");
  EXPECT_EQ(lib.BinFor(0.4).name, "mid");
  EXPECT_EQ(lib.BinFor(0.699).name, "mid");
  EXPECT_EQ(lib.BinFor(0.7).name, "high");
  EXPECT_EQ(lib.BinFor(1.0).name, "high");
  EXPECT_EQ(lib.BinFor(-0.5).name, "low");  // clamped
  EXPECT_EQ(lib.BinFor(7.0).name, "high");
  EXPECT_THROW(lib.ClipsFor(Emotion::kJoy, "extreme"), Error);
}

// Peak |value| of a clip's stroke joint.
double StrokeAmplitude(const Clip& clip) {
  const Track& t = clip.tracks()[static_cast<size_t>(clip.TrackIndex(clip.stroke_joint()))];
  return std::abs(t.ValueAt(PeakDisplacementTime(t)));
}

TEST_F(ShippedLibraryTest, IntensityScalesAmplitudeAndSpeed) {
  for (Emotion e : kAllEmotions) {
    const Clip& low = *library_->ClipsFor(e, "low")[0];
    const Clip& mid = *library_->ClipsFor(e, "mid")[0];
    const Clip& high = *library_->ClipsFor(e, "high")[0];
    EXPECT_LT(StrokeAmplitude(low), StrokeAmplitude(mid)) << EmotionName(e);
    EXPECT_LT(StrokeAmplitude(mid), StrokeAmplitude(high)) << EmotionName(e);
    EXPECT_GT(low.sync().stroke, mid.sync().stroke) << EmotionName(e);  // slower: later stroke
    EXPECT_GT(mid.sync().stroke, high.sync().stroke) << EmotionName(e);
  }
}

TEST_F(ShippedLibraryTest, EmotionsAreDistinct) {
  // Pose at the stroke of each "high" clip, as a vector over the robot's joints; every pair differs clearly.
  RobotLimits robot = LoadRobotLimits(kFixture);
  std::vector<std::vector<double>> poses;
  for (Emotion e : kAllEmotions) {
    const Clip& clip = *library_->ClipsFor(e, "high")[0];
    std::vector<double> pose(robot.joints.size(), 0.0);
    for (size_t j = 0; j < robot.joints.size(); ++j) {
      const int k = clip.TrackIndex(robot.joints[j].name);
      // normalise by the joint range so eye strokes (mm) count as much as head angles
      if (k >= 0) pose[j] = clip.tracks()[static_cast<size_t>(k)].ValueAt(clip.sync().stroke) / robot.joints[j].upper;
    }
    poses.push_back(pose);
  }
  for (size_t a = 0; a < poses.size(); ++a)
    for (size_t b = a + 1; b < poses.size(); ++b) {
      double d2 = 0;
      for (size_t j = 0; j < poses[a].size(); ++j) d2 += (poses[a][j] - poses[b][j]) * (poses[a][j] - poses[b][j]);
      EXPECT_GT(std::sqrt(d2), 0.3) << EmotionName(kAllEmotions[a]) << " vs " << EmotionName(kAllEmotions[b]);
    }
}

TEST_F(ShippedLibraryTest, DesignedDirections) {
  auto stroke_value = [&](Emotion e, const char* joint) {
    const Clip& c = *library_->ClipsFor(e, "high")[0];
    const int k = c.TrackIndex(joint);
    return k < 0 ? 0.0 : c.tracks()[static_cast<size_t>(k)].ValueAt(c.sync().stroke);
  };
  EXPECT_GT(stroke_value(Emotion::kSadness, "neck_pitch"), 0.3);   // droops forward/down
  EXPECT_GT(stroke_value(Emotion::kAnger, "neck_pitch"), 0.3);     // leans in
  EXPECT_LT(stroke_value(Emotion::kFear, "neck_pitch"), -0.2);     // recoils back
  EXPECT_GT(std::abs(stroke_value(Emotion::kFear, "base_yaw")), 0.1);
  EXPECT_GT(stroke_value(Emotion::kSurprise, "left_eye_stroke"), 0.01);  // eyes out
  EXPECT_LT(stroke_value(Emotion::kFear, "left_eye_stroke"), -0.005);    // eyes in
  EXPECT_GT(std::abs(stroke_value(Emotion::kDisgust, "base_yaw")), 0.3); // turns away
  EXPECT_GT(std::abs(stroke_value(Emotion::kContempt, "neck_roll")), 0.2);
  // sadness is the slowest, anger faster
  EXPECT_GT(library_->ClipsFor(Emotion::kSadness, "high")[0]->duration_s(),
            library_->ClipsFor(Emotion::kAnger, "high")[0]->duration_s());
}

// ---- broken indexes, written to a temporary folder ------------------------------------------------------------

class BrokenLibraryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("gesture_lib_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    for (const auto& entry : fs::directory_iterator(fs::path(kShippedIndex).parent_path()))
      if (entry.path().extension() == ".json") fs::copy_file(entry.path(), dir_ / entry.path().filename());
    index_ = json::parse(ReadFile((dir_ / "library.json").string()));
  }
  void TearDown() override { fs::remove_all(dir_); }
  LibraryReport Lint() {
    WriteFileAtomic((dir_ / "library.json").string(), index_.dump(2));
    return LintLibrary((dir_ / "library.json").string(), LoadRobotLimits(kFixture));
  }
  std::string FirstError() {
    auto r = Lint();
    return r.issues.empty() ? "(none)" : r.issues.front().what();
  }
  std::string Index() const { return (dir_ / "library.json").string(); }
  fs::path dir_;
  json index_;
};

TEST_F(BrokenLibraryTest, CopyIsValid) { EXPECT_EQ(FirstError(), "(none)"); }

TEST_F(BrokenLibraryTest, MissingEntry) {
  index_["clips"]["joy"].erase("mid");
  EXPECT_EQ(FirstError(), "[gesture.library.missing_entry] " + Index() +
                              ": clips.joy.mid: no valid clip for this emotion and bin (every emotion x bin needs one)");
}

TEST_F(BrokenLibraryTest, BinsMustTileZeroToOne) {
  index_["bins"][1]["min"] = 0.5;
  EXPECT_EQ(FirstError(), "[gesture.library.bins] " + Index() +
                              ": bins[1].min: bins must tile [0, 1] in order; expected min 0.40");
}

TEST_F(BrokenLibraryTest, MetadataMustMatchTheEntry) {
  index_["clips"]["anger"]["high"] = "joy_high.json";
  EXPECT_EQ(FirstError(), "[gesture.library.metadata_mismatch] " + Index() +
                              ": clips.anger.high: clip 'joy_high' says emotion 'joy', bin 'high' but is listed "
                              "under anger/high");
}

TEST_F(BrokenLibraryTest, ClipErrorsNameTheClipFileAndLintCollectsThemAll) {
  json clip = json::parse(ReadFile((dir_ / "joy_high.json").string()));
  clip["tracks"][0]["keys"][2]["value"] = 0.9;  // neck_pitch stroke beyond 0.6
  WriteFileAtomic((dir_ / "joy_high.json").string(), clip.dump(2));
  json clip2 = json::parse(ReadFile((dir_ / "fear_low.json").string()));
  clip2["sync"].erase("relax");
  WriteFileAtomic((dir_ / "fear_low.json").string(), clip2.dump(2));
  auto report = Lint();
  std::set<std::string> ids;
  for (const auto& e : report.issues) ids.insert(e.id());
  EXPECT_TRUE(ids.count("clip.position_limit"));
  EXPECT_TRUE(ids.count("clip.missing_field"));
  bool found = false;
  for (const auto& e : report.issues)
    if (std::string(e.what()) == "[gesture.clip.position_limit] " + (dir_ / "joy_high.json").string() +
                                     ": clip 'joy_high' track 'neck_pitch' key 2: value 0.9 exceeds upper limit 0.6 rad")
      found = true;
  EXPECT_TRUE(found) << report.issues.front().what();
  EXPECT_THROW(LoadLibrary(Index(), LoadRobotLimits(kFixture)), Error);
}

TEST_F(BrokenLibraryTest, SeveralClipsPerEntryAndIdleMustLoop) {
  index_["clips"]["joy"]["high"] = json::array({"joy_high.json", "joy_high.json"});
  EXPECT_EQ(FirstError(), "(none)");
  index_["idle"] = "neutral_low.json";
  EXPECT_EQ(FirstError(), "[gesture.library.value] " + Index() +
                              ": idle: the idle clip 'neutral_low' must have \"loop\": true");
}

TEST(LibraryIndexTest, Recognised) {
  EXPECT_TRUE(IsLibraryIndex(R"({"format": "gesture-library/1"})"));
  EXPECT_FALSE(IsLibraryIndex(R"({"format": "gesture-clip/1"})"));
  EXPECT_FALSE(IsLibraryIndex("not json"));
}

}  // namespace
}  // namespace gesture::animation
