#include "animation/library.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <functional>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>

#include "animation/validate.h"
#include "core/file_util.h"
#include "core/paths.h"
#include "support/error_id.h"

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
  EXPECT_EQ(lib.all_clips().size(), 49u);  // idle + 8 emotions x 3 bins x 2 variants
  ASSERT_TRUE(lib.idle());
  EXPECT_TRUE(lib.idle()->loop());
  for (Emotion e : kAllEmotions)
    for (const auto& bin : lib.bins()) {
      const auto& clips = lib.ClipsFor(e, bin.name);
      ASSERT_EQ(clips.size(), 2u);
      EXPECT_EQ(clips[0]->name(), std::string(EmotionName(e)) + "_" + bin.name);
      EXPECT_EQ(clips[1]->name(), std::string(EmotionName(e)) + "_" + bin.name + "_b");
    }
  EXPECT_TRUE(LintLibrary(kShippedIndex, LoadRobotLimits(kFixture)).notes.empty());  // no single-variant bin
}

// Pose at the clip's stroke over the robot's joints, each normalised by its range (eye strokes in mm count as much
// as head angles).
std::vector<double> StrokePose(const Clip& clip, const RobotLimits& robot) {
  std::vector<double> pose(robot.joints.size(), 0.0);
  for (size_t j = 0; j < robot.joints.size(); ++j) {
    const int k = clip.TrackIndex(robot.joints[j].name);
    if (k >= 0) pose[j] = clip.tracks()[static_cast<size_t>(k)].ValueAt(clip.sync().stroke) / robot.joints[j].upper;
  }
  return pose;
}

double Distance(const std::vector<double>& a, const std::vector<double>& b) {
  double d2 = 0;
  for (size_t j = 0; j < a.size(); ++j) d2 += (a[j] - b[j]) * (a[j] - b[j]);
  return std::sqrt(d2);
}

std::string SyncPattern(const Clip& c) {
  const SyncPoints& s = c.sync();
  const double t[5] = {s.start, s.ready, s.stroke, s.relax, s.end};
  std::string out;
  for (int i = 1; i < 5; ++i) out += t[i] == t[i - 1] ? '=' : '<';
  return out;
}

// Variant b of every bin is another motion than variant a, but the same gesture: emotion, bin, stroke joint,
// sync-point order and stroke-joint peak (equal: a gesture blended after the other variant still peaks at its own
// stroke).
TEST_F(ShippedLibraryTest, FilesAreTheIndexThenEachClipFileOnce) {
  const std::vector<std::string>& files = library_->files();
  ASSERT_EQ(files.size(), library_->all_clips().size() + 1);
  EXPECT_EQ(files.front(), kShippedIndex);
  // every clip's file, in the order all_clips() lists them (idle first)
  for (size_t i = 0; i < library_->all_clips().size(); ++i)
    EXPECT_EQ(files[i + 1], library_->all_clips()[i]->source()) << i;
  EXPECT_EQ(std::set<std::string>(files.begin(), files.end()).size(), files.size());
}

TEST_F(ShippedLibraryTest, VariantsDifferButKeepTheCharacter) {
  const RobotLimits robot = LoadRobotLimits(kFixture);
  for (Emotion e : kAllEmotions)
    for (const auto& bin : library_->bins()) {
      const auto& clips = library_->ClipsFor(e, bin.name);
      ASSERT_EQ(clips.size(), 2u);
      const Clip& a = *clips[0];
      const Clip& b = *clips[1];
      const std::string what = a.name() + " vs " + b.name();
      const std::vector<double> pose_a = StrokePose(a, robot), pose_b = StrokePose(b, robot);
      const std::vector<double> home(pose_a.size(), 0.0);
      // at least 25 % of variant a's own displacement from home apart (bins differ in amplitude)
      EXPECT_GT(Distance(pose_a, pose_b), 0.25 * Distance(pose_a, home)) << what;
      EXPECT_EQ(a.metadata().emotion, b.metadata().emotion) << what;
      EXPECT_EQ(a.metadata().intensity_bin, b.metadata().intensity_bin) << what;
      EXPECT_EQ(a.stroke_joint(), b.stroke_joint()) << what;
      EXPECT_EQ(SyncPattern(a), SyncPattern(b)) << what;
      EXPECT_EQ(SyncPattern(a), "<<<<") << what;
      const Track& ta = a.tracks()[static_cast<size_t>(a.TrackIndex(a.stroke_joint()))];
      const Track& tb = b.tracks()[static_cast<size_t>(b.TrackIndex(b.stroke_joint()))];
      const double pa = std::abs(ta.ValueAt(a.sync().stroke)), pb = std::abs(tb.ValueAt(b.sync().stroke));
      EXPECT_NEAR(pb, pa, 1e-9) << what;
    }
}

// Every shipped clip has an amplitude range, low bins scale more than high ones, and the clip at its largest scale
// stays within the shipped robot's limits (ValidateClip checks the largest scale; this pins that it is > 1).
TEST_F(ShippedLibraryTest, ClipsHaveAmplitudeRangesWithinTheLimits) {
  if (!fs::exists(kShippedRobot)) GTEST_SKIP() << "robots/haru/haru.urdf not present";
  const RobotLimits robot = LoadRobotLimits(kShippedRobot);
  for (Emotion e : kAllEmotions)
    for (const auto& bin : library_->bins())
      for (const auto& clip : library_->ClipsFor(e, bin.name)) {
        ASSERT_TRUE(clip->amplitude()) << clip->name();
        const AmplitudeRange& a = *clip->amplitude();
        EXPECT_GT(a.at_bin_min, 0.5) << clip->name();
        EXPECT_LT(a.at_bin_min, 1.0) << clip->name();
        EXPECT_GT(a.at_bin_max, 1.0) << clip->name();
        EXPECT_LE(a.at_bin_max, 1.2) << clip->name();
        EXPECT_TRUE(ValidateClip(ScaleAmplitude(*clip, a.at_bin_max), robot).empty()) << clip->name();
      }
  EXPECT_FALSE(library_->idle()->amplitude());
}

TEST_F(ShippedLibraryTest, ChooseVariantAlternatesDeterministically) {
  const Library& lib = *library_;
  auto choose = [&](int word, const std::string& previous) {
    return lib.ChooseVariant(Emotion::kJoy, "high", word, previous)->name();
  };
  // word index mod 2 ...
  EXPECT_EQ(choose(0, ""), "joy_high");
  EXPECT_EQ(choose(1, ""), "joy_high_b");
  EXPECT_EQ(choose(6, "anger_high"), "joy_high");
  EXPECT_EQ(choose(-1, ""), "joy_high_b");  // mod for negative indexes too
  // ... unless that repeats the previous gesture's clip
  EXPECT_EQ(choose(0, "joy_high"), "joy_high_b");
  EXPECT_EQ(choose(1, "joy_high_b"), "joy_high");
  EXPECT_EQ(choose(1, "joy_high"), "joy_high_b");
  // A run of gestures in one bin on irregular words: never the same clip twice in a row, both variants used,
  // and the same run again gives the same clips.
  const std::vector<int> words = {2, 4, 5, 9, 11, 12, 14, 20, 21, 30};
  auto run = [&] {
    std::vector<std::string> out;
    std::string previous;
    for (int w : words) out.push_back(previous = choose(w, previous));
    return out;
  };
  const auto clips = run();
  for (size_t i = 1; i < clips.size(); ++i) EXPECT_NE(clips[i], clips[i - 1]) << i;
  EXPECT_EQ(clips, run());
  EXPECT_EQ(clips.front(), "joy_high");  // word 2: 2 mod 2 = 0, no previous
  EXPECT_THROW(lib.ChooseVariant(Emotion::kJoy, "extreme", 0, ""), Error);
}

TEST(AmplitudeScaleTest, LinearInsideTheBinAndClamped) {
  auto clip = [](std::optional<AmplitudeRange> a) {
    Track t{"neck_pitch", {{0.0, 0.0, Interpolation::kCubic}, {0.5, 0.3, Interpolation::kCubic}, {1.0, 0.0}}, {}};
    return Clip("c", "c.json", 1.0, false, "neck_pitch", {0, 0.2, 0.5, 0.7, 1.0}, {t}, {}, {}, a);
  };
  const Clip scaled = clip(AmplitudeRange{0.8, 1.2});
  const IntensityBin mid{"mid", 0.4, 0.7};
  EXPECT_DOUBLE_EQ(AmplitudeScale(scaled, mid, 0.4), 0.8);
  EXPECT_NEAR(AmplitudeScale(scaled, mid, 0.55), 1.0, 1e-12);
  EXPECT_NEAR(AmplitudeScale(scaled, mid, 0.475), 0.9, 1e-12);
  EXPECT_DOUBLE_EQ(AmplitudeScale(scaled, mid, 0.7), 1.2);
  EXPECT_DOUBLE_EQ(AmplitudeScale(scaled, mid, 0.1), 0.8);   // below the bin: its min
  EXPECT_DOUBLE_EQ(AmplitudeScale(scaled, mid, 0.95), 1.2);  // above: its max
  const IntensityBin high{"high", 0.7, 1.0};
  EXPECT_DOUBLE_EQ(AmplitudeScale(scaled, high, 3.0), 1.2);              // intensity clamped to 1 first
  EXPECT_DOUBLE_EQ(AmplitudeScale(clip(std::nullopt), mid, 0.69), 1.0);  // no "amplitude": never scaled
  // ScaleAmplitude scales the curve and its speed around 0, not the times.
  const Clip big = ScaleAmplitude(scaled, 1.2);
  EXPECT_NEAR(big.tracks()[0].ValueAt(0.3), 1.2 * scaled.tracks()[0].ValueAt(0.3), 1e-12);
  EXPECT_NEAR(big.tracks()[0].VelocityAt(0.2), 1.2 * scaled.tracks()[0].VelocityAt(0.2), 1e-12);
  EXPECT_DOUBLE_EQ(big.sync().stroke, 0.5);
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
  for (Emotion e : kAllEmotions) poses.push_back(StrokePose(*library_->ClipsFor(e, "high")[0], robot));
  for (size_t a = 0; a < poses.size(); ++a)
    for (size_t b = a + 1; b < poses.size(); ++b)
      EXPECT_GT(Distance(poses[a], poses[b]), 0.3)
          << EmotionName(kAllEmotions[a]) << " vs " << EmotionName(kAllEmotions[b]);
}

TEST_F(ShippedLibraryTest, DesignedDirections) {
  auto stroke_value = [&](Emotion e, const char* joint) {
    const Clip& c = *library_->ClipsFor(e, "high")[0];
    const int k = c.TrackIndex(joint);
    return k < 0 ? 0.0 : c.tracks()[static_cast<size_t>(k)].ValueAt(c.sync().stroke);
  };
  EXPECT_GT(stroke_value(Emotion::kSadness, "neck_pitch"), 0.3);  // droops forward/down
  EXPECT_GT(stroke_value(Emotion::kAnger, "neck_pitch"), 0.3);    // leans in
  EXPECT_LT(stroke_value(Emotion::kFear, "neck_pitch"), -0.2);    // recoils back
  EXPECT_GT(std::abs(stroke_value(Emotion::kFear, "base_yaw")), 0.1);
  EXPECT_GT(stroke_value(Emotion::kSurprise, "left_eye_stroke"), 0.01);   // eyes out
  EXPECT_LT(stroke_value(Emotion::kFear, "left_eye_stroke"), -0.005);     // eyes in
  EXPECT_GT(std::abs(stroke_value(Emotion::kDisgust, "base_yaw")), 0.3);  // turns away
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
  EXPECT_EQ(FirstError(),
            "[gesture.library.missing_entry] " + Index() +
                ": clips.joy.mid: no valid clip for this emotion and bin (every emotion x bin needs one)");
}

TEST_F(BrokenLibraryTest, BinsMustTileZeroToOne) {
  index_["bins"][1]["min"] = 0.5;
  EXPECT_EQ(FirstError(),
            "[gesture.library.bins] " + Index() + ": bins[1].min: bins must tile [0, 1] in order; expected min 0.40");
}

// A clip listed under another emotion or bin than its metadata names is a remap: the library loads, records it
// and lint warns (docs/animation-format.md, "Remapping").
TEST_F(BrokenLibraryTest, AClipListedUnderAnotherEmotionOrBinIsARemap) {
  index_["clips"]["anger"]["high"] = "joy_high.json";
  index_["clips"]["joy"]["mid"] = json::array({"joy_high.json"});
  const LibraryReport report = Lint();
  EXPECT_TRUE(report.issues.empty()) << report.issues.front().what();
  ASSERT_EQ(report.warnings.size(), 2u);
  EXPECT_EQ(report.warnings[0].id(), "library.remapped");
  EXPECT_EQ(report.warnings[0].where().file, Index());
  EXPECT_EQ(report.warnings[0].where().field, "clips.anger.high");
  EXPECT_EQ(std::string(report.warnings[1].what()),
            "[gesture.library.remapped] " + Index() +
                ": clips.joy.mid[0]: clip 'joy_high' (authored for joy/high) is listed under joy/mid");
  ASSERT_EQ(report.notes.size(), 2u) << "both bins now have one clip";
  EXPECT_EQ(report.notes[0].where().field, "clips.joy.mid");  // in emotion order

  const Library lib = LoadLibrary(Index(), LoadRobotLimits(kFixture));
  ASSERT_EQ(lib.remaps().size(), 2u);
  const ClipRemap& r = lib.remaps()[1];
  EXPECT_EQ(r.clip, "joy_high");
  EXPECT_EQ(r.authored_emotion, "joy");
  EXPECT_EQ(r.authored_bin, "high");
  EXPECT_EQ(r.emotion, Emotion::kJoy);
  EXPECT_EQ(r.bin, "mid");
  EXPECT_EQ(r.field, "clips.joy.mid[0]");
  EXPECT_EQ(lib.remaps()[0].emotion, Emotion::kAnger);
  EXPECT_EQ(lib.remaps()[0].bin, "high");
  EXPECT_EQ(lib.RemapOf(Emotion::kJoy, "mid", "joy_high"), &r);
  EXPECT_EQ(lib.RemapOf(Emotion::kJoy, "high", "joy_high"), nullptr) << "listed where it was authored for";
  EXPECT_EQ(lib.RemapOf(Emotion::kJoy, "mid", "joy_mid"), nullptr) << "not listed there";
  // The slot decides what plays: joy/mid plays the high clip.
  EXPECT_EQ(lib.ChooseVariant(Emotion::kJoy, "mid", 3, "")->name(), "joy_high");
  EXPECT_EQ(lib.ClipsFor(Emotion::kAnger, "high").front()->name(), "joy_high");
}

// A metadata field the clip leaves out names no other slot; the one it gives still counts.
TEST_F(BrokenLibraryTest, AMetadataFieldLeftOutIsNoRemap) {
  json clip = json::parse(ReadFile((dir_ / "joy_high.json").string()));
  clip["name"] = "plain_high";
  clip["metadata"].erase("emotion");
  WriteFileAtomic((dir_ / "plain_high.json").string(), clip.dump(2));
  index_["clips"]["anger"]["high"] = json::array({"plain_high.json", "anger_high_b.json"});
  LibraryReport report = Lint();
  EXPECT_TRUE(report.issues.empty()) << report.issues.front().what();
  EXPECT_TRUE(report.warnings.empty()) << report.warnings.front().what();
  index_["clips"]["anger"]["high"] = json::array({"anger_high.json", "anger_high_b.json"});
  index_["clips"]["anger"]["mid"] = json::array({"plain_high.json"});
  report = Lint();
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_EQ(report.warnings[0].message(), "clip 'plain_high' (authored for anger/high) is listed under anger/mid");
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
    if (std::string(e.what()) ==
        "[gesture.clip.position_limit] " + (dir_ / "joy_high.json").string() +
            ": clip 'joy_high' track 'neck_pitch' key 2: value 0.9 exceeds upper limit 0.6 rad")
      found = true;
  EXPECT_TRUE(found) << report.issues.front().what();
  EXPECT_THROW(LoadLibrary(Index(), LoadRobotLimits(kFixture)), Error);
}

TEST_F(BrokenLibraryTest, SeveralClipsPerEntryAndIdleMustLoop) {
  index_["clips"]["joy"]["high"] = json::array({"joy_high_b.json", "joy_high.json"});
  EXPECT_EQ(FirstError(), "(none)");
  index_["idle"] = "neutral_low.json";
  EXPECT_EQ(FirstError(),
            "[gesture.library.value] " + Index() + ": idle: the idle clip 'neutral_low' must have \"loop\": true");
}

TEST_F(BrokenLibraryTest, AClipListedTwiceInABin) {
  index_["clips"]["joy"]["high"] = json::array({"joy_high.json", "joy_high_b.json", "joy_high.json"});
  EXPECT_EQ(FirstError(),
            "[gesture.library.duplicate_variant] " + Index() +
                ": clips.joy.high[2]: clip 'joy_high' is listed twice under joy/high (each variant once)");
  EXPECT_THROW(LoadLibrary(Index(), LoadRobotLimits(kFixture)), Error);
}

TEST_F(BrokenLibraryTest, VariantsOfABinShareTheSyncPointOrder) {
  json clip = json::parse(ReadFile((dir_ / "joy_high_b.json").string()));
  clip["sync"]["ready"] = clip["sync"]["stroke"];  // no preparation phase: ready = stroke
  WriteFileAtomic((dir_ / "joy_high_b.json").string(), clip.dump(2));
  EXPECT_EQ(FirstError(), "[gesture.library.variant_sync] " + Index() +
                              ": clips.joy.high[1]: variant 'joy_high_b' has sync points start < ready = stroke < "
                              "relax < end but 'joy_high' has start < ready < stroke < relax < end (variants of one "
                              "bin keep the same sync-point order)");
}

TEST_F(BrokenLibraryTest, ASingleVariantIsANoteNotAnIssue) {
  index_["clips"]["fear"]["mid"] = "fear_mid.json";
  const LibraryReport report = Lint();
  EXPECT_TRUE(report.issues.empty());
  ASSERT_EQ(report.notes.size(), 1u);
  EXPECT_EQ(
      std::string(report.notes[0].what()),
      "[gesture.library.single_variant] " + Index() +
          ": clips.fear.mid: only one clip ('fear_mid'): every gesture of this bin looks the same; add a variant");
  EXPECT_EQ(report.variant_count, 47u);
  // With one variant the choice has nothing to alternate with: the same clip again.
  const Library lib = LoadLibrary(Index(), LoadRobotLimits(kFixture));
  EXPECT_EQ(lib.ChooseVariant(Emotion::kFear, "mid", 4, "fear_mid")->name(), "fear_mid");
}

TEST_F(BrokenLibraryTest, ChooseVariantAmongThree) {
  json clip = json::parse(ReadFile((dir_ / "joy_high_b.json").string()));
  clip["name"] = "joy_high_c";
  WriteFileAtomic((dir_ / "joy_high_c.json").string(), clip.dump(2));
  index_["clips"]["joy"]["high"] = json::array({"joy_high.json", "joy_high_b.json", "joy_high_c.json"});
  ASSERT_EQ(FirstError(), "(none)");
  const Library lib = LoadLibrary(Index(), LoadRobotLimits(kFixture));
  auto choose = [&](int word, const std::string& previous) {
    return lib.ChooseVariant(Emotion::kJoy, "high", word, previous)->name();
  };
  EXPECT_EQ(choose(4, ""), "joy_high_b");            // 4 mod 3 = 1
  EXPECT_EQ(choose(4, "joy_high_b"), "joy_high_c");  // the next one
  EXPECT_EQ(choose(5, "joy_high_c"), "joy_high");    // wraps around
  EXPECT_EQ(choose(3, "joy_high_c"), "joy_high");    // not the previous one: unchanged
}

TEST_F(BrokenLibraryTest, AmplitudeBeyondTheLimitsNamesFileAndField) {
  json clip = json::parse(ReadFile((dir_ / "anger_high.json").string()));
  clip["amplitude"] = {{"at_bin_min", 0.9}, {"at_bin_max", 1.4}};      // 0.4 rad neck pitch x 1.4 = 0.56 (< 0.6) but
  WriteFileAtomic((dir_ / "anger_high.json").string(), clip.dump(2));  // 2.25 rad/s x 1.4 > 2.5 rad/s
  const LibraryReport report = Lint();
  ASSERT_FALSE(report.issues.empty());
  EXPECT_EQ(report.issues.front().id(), "clip.velocity_limit");
  EXPECT_EQ(report.issues.front().where().file, (dir_ / "anger_high.json").string());
  EXPECT_EQ(report.issues.front().where().field,
            "clip 'anger_high' track 'neck_pitch' keys 1-2 at amplitude.at_bin_max");
}

// The commands' way of loading: empty paths are the shipped library and robot; a given URDF is the one checked.
TEST(LibrarySourceTest, DefaultsAreTheShippedLibraryAndRobot) {
  const Library shipped = LoadLibrary(LibrarySource{});
  EXPECT_EQ(shipped.source(), DataPath("animations/library.json"));
  EXPECT_EQ(shipped.all_clips().size(), 49u);
  EXPECT_EQ(shipped.robot().joints.size(), LoadRobotLimits(kShippedRobot).joints.size());
  const Library fixture = LoadLibrary({.index_path = kShippedIndex, .urdf_path = kFixture});
  EXPECT_EQ(fixture.source(), kShippedIndex);
  EXPECT_EQ(fixture.robot().joints.size(), LoadRobotLimits(kFixture).joints.size());
  EXPECT_EQ(testing::ErrorId([] { LoadLibrary({.urdf_path = "/nonexistent/robot.urdf"}); }), "io.read");
}

TEST(LibraryIndexTest, Recognised) {
  EXPECT_TRUE(IsLibraryIndex(R"({"format": "gesture-library/1"})"));
  EXPECT_FALSE(IsLibraryIndex(R"({"format": "gesture-clip/1"})"));
  EXPECT_FALSE(IsLibraryIndex("not json"));
}

// LintLibraryText reads the index from memory (the fuzz target's entry point) and clips relative to index_path;
// a number too large for a double (found by tests/fuzz) is library.parse with its line, not a library exception.
TEST(LibraryTextTest, LintsTextAndReportsNumberOverflowWithLine) {
  const auto robot = LoadRobotLimits(kFixture);
  EXPECT_TRUE(LintLibraryText(ReadFile(kShippedIndex), kShippedIndex, robot).issues.empty());
  const auto report = LintLibraryText("{\"format\": \"gesture-library/1\",\n \"bins\": 1e999}", kShippedIndex, robot);
  ASSERT_EQ(report.issues.size(), 1u);
  EXPECT_EQ(report.issues[0].id(), "library.parse");
  EXPECT_EQ(report.issues[0].where().line, 2);
  EXPECT_NE(report.issues[0].message().find("1e999"), std::string::npos) << report.issues[0].what();
}

// A clip path that names a device was read without end (/dev/zero: 4.7 GB in 20 s); one with a NUL byte was cut
// at the NUL and loaded another file. Both are issues of their field now.
TEST(LibraryTextTest, DeviceAndNulClipPathsAreIssuesNotReads) {
  const auto robot = LoadRobotLimits(kFixture);
  nlohmann::json index = nlohmann::json::parse(ReadFile(kShippedIndex));
  index["idle"] = "/dev/zero";
  index["clips"]["joy"]["high"] = {"/dev/urandom", std::string("joy_high.json") + '\0' + ".bak"};
  const auto report = LintLibraryText(index.dump(), kShippedIndex, robot);
  std::vector<std::string> messages;
  for (const Error& e : report.issues) messages.push_back(e.what());
  bool zero = false, urandom = false, nul = false;
  for (const Error& e : report.issues) {
    if (e.id() == "io.read" && e.where().file == "/dev/zero")
      zero = e.message() == "is a character device, expected a regular file";
    if (e.id() == "io.read" && e.where().file == "/dev/urandom") urandom = true;
    if (e.id() == "library.value" && e.message().find("NUL byte") != std::string::npos) nul = true;
  }
  EXPECT_TRUE(zero) << ::testing::PrintToString(messages);
  EXPECT_TRUE(urandom) << ::testing::PrintToString(messages);
  EXPECT_TRUE(nul) << ::testing::PrintToString(messages);
}

// ---- the "beats" section (docs/animation-format.md "Beat styles") ---------------------------------------------

TEST_F(ShippedLibraryTest, EveryEmotionHasABeatStyle) {
  for (Emotion e : kAllEmotions) {
    const BeatStyle* style = library_->BeatStyleFor(e);
    ASSERT_NE(style, nullptr) << EmotionName(e);
    EXPECT_FALSE(style->joints.empty()) << EmotionName(e);
  }
  const BeatStyle& anger = *library_->BeatStyleFor(Emotion::kAnger);
  ASSERT_EQ(anger.joints.size(), 2u);
  EXPECT_EQ(anger.joints[0].joint, "base_yaw");
  EXPECT_DOUBLE_EQ(anger.joints[0].amplitude, 0.025);
  EXPECT_EQ(anger.joints[1].joint, "neck_pitch");
  EXPECT_DOUBLE_EQ(anger.joints[1].amplitude, 0.09);
  EXPECT_DOUBLE_EQ(anger.min_spacing_ms, 260.0);
  EXPECT_DOUBLE_EQ(anger.min_strength, 0.15);
  EXPECT_DOUBLE_EQ(anger.rebound, -0.6);
  EXPECT_DOUBLE_EQ(anger.settle_ms, 160.0);
  EXPECT_DOUBLE_EQ(anger.max_gap_ms, 900.0);
  EXPECT_DOUBLE_EQ(anger.min_scale, BeatStyle{}.min_scale) << "left out: the default";
}

// The shipped index with its "beats" section changed, linted from memory: "id field: message" of each issue.
std::vector<std::string> BeatIssues(const std::function<void(json&)>& change, LibraryReport* report_out = nullptr) {
  json index = json::parse(ReadFile(kShippedIndex));
  change(index["beats"]);
  const LibraryReport report = LintLibraryText(index.dump(2), kShippedIndex, LoadRobotLimits(kFixture));
  std::vector<std::string> out;
  for (const Error& e : report.issues) {
    EXPECT_EQ(e.where().file, kShippedIndex) << e.what();
    out.push_back(e.id() + " " + e.where().field + ": " + e.message());
  }
  if (report_out) *report_out = report;
  return out;
}

using Strings = std::vector<std::string>;

TEST(LibraryBeatsTest, TypeErrorsNameTheField) {
  EXPECT_EQ(BeatIssues([](json& b) { b = 3; }),
            Strings{"library.type beats: expected an object emotion -> beat style"});
  EXPECT_EQ(BeatIssues([](json& b) { b["anger"] = 5; }),
            Strings{"library.type beats.anger: expected a beat style object"});
  for (const json& joints : {json::array({1}), json::object(), json("neck_pitch")})
    EXPECT_EQ(BeatIssues([&](json& b) { b["anger"]["joints"] = joints; }),
              Strings{"library.type beats.anger.joints: expected an object joint -> amplitude (rad, or m for a slide)"})
        << joints.dump();
  EXPECT_EQ(BeatIssues([](json& b) { b["anger"]["joints"]["neck_pitch"] = "0.1"; }),
            Strings{"library.type beats.anger.joints.neck_pitch: expected an amplitude (a number)"});
  EXPECT_EQ(BeatIssues([](json& b) { b["fear"]["rebound"] = "-0.5"; }),
            Strings{"library.type beats.fear.rebound: expected a number"});
}

TEST(LibraryBeatsTest, UnknownAndMissingFields) {
  EXPECT_EQ(BeatIssues([](json& b) { b["joy"]["tempo_bpm"] = 120; }),
            Strings{"library.unknown_field beats.joy.tempo_bpm: unknown field (expected joints, min_spacing_ms, "
                    "min_strength, rebound, min_scale, settle_ms, max_gap_ms)"});
  EXPECT_EQ(BeatIssues([](json& b) { b["joy"].erase("joints"); }),
            Strings{"library.missing_field beats.joy.joints: required: joint -> amplitude"});
  // Every broken style is reported, not just the first.
  EXPECT_EQ(BeatIssues([](json& b) {
              b["joy"].erase("joints");
              b["sadness"]["rebound"] = true;
            }),
            (Strings{"library.missing_field beats.joy.joints: required: joint -> amplitude",
                     "library.type beats.sadness.rebound: expected a number"}));
}

TEST(LibraryBeatsTest, AnUnknownEmotionIsAValueError) {
  const Strings issues = BeatIssues([](json& b) { b["glee"] = b["joy"]; });
  ASSERT_EQ(issues.size(), 1u);
  EXPECT_EQ(issues[0].rfind("library.value beats.glee: unknown emotion 'glee'; expected one of ", 0), 0u) << issues[0];
}

// The style's values go through ValidateBeatStyle against the robot (library.beats, its fields under beats.<emotion>).
TEST(LibraryBeatsTest, StylesAreValidatedAgainstTheRobot) {
  EXPECT_EQ(BeatIssues([](json& b) { b["anger"]["min_spacing_ms"] = 50; }),
            Strings{"library.beats beats.anger.min_spacing_ms: expected 100..5000 ms, got 50"});
  EXPECT_EQ(BeatIssues([](json& b) { b["anger"]["joints"]["tail"] = 0.1; }),
            Strings{"library.beats beats.anger.joints.tail: joint 'tail' is not a movable joint of robot "
                    "'haru_fixture'"});
}

TEST(LibraryBeatsTest, AnEmotionLeftOutIsANoteAndAnAliasCounts) {
  LibraryReport report;
  EXPECT_EQ(BeatIssues([](json& b) { b.erase("sadness"); }, &report), Strings{});
  ASSERT_EQ(report.notes.size(), 1u);
  EXPECT_EQ(report.notes[0].id(), "library.no_beats");
  EXPECT_EQ(report.notes[0].where().file, kShippedIndex);
  EXPECT_EQ(report.notes[0].where().field, "beats.sadness");
  EXPECT_EQ(report.notes[0].message(), "no beat style: this emotion plays no beat layer");
  EXPECT_EQ(BeatIssues(
                [](json& b) {
                  b["happiness"] = b["joy"];
                  b.erase("joy");
                },
                &report),
            Strings{});
  EXPECT_TRUE(report.notes.empty()) << report.notes[0].what();
  // Without a "beats" section no emotion plays beats, and nothing is noted: the section is optional.
  json index = json::parse(ReadFile(kShippedIndex));
  index.erase("beats");
  const LibraryReport none = LintLibraryText(index.dump(2), kShippedIndex, LoadRobotLimits(kFixture));
  EXPECT_TRUE(none.issues.empty());
  EXPECT_TRUE(none.notes.empty());
}

TEST_F(BrokenLibraryTest, BeatStyleForFollowsTheSection) {
  const json joy = index_["beats"]["joy"];
  index_["beats"].erase("joy");
  index_["beats"]["happiness"] = joy;
  index_["beats"].erase("sadness");
  EXPECT_EQ(FirstError(), "(none)");
  const Library lib = LoadLibrary(Index(), LoadRobotLimits(kFixture));
  EXPECT_EQ(lib.BeatStyleFor(Emotion::kSadness), nullptr);
  const BeatStyle* style = lib.BeatStyleFor(Emotion::kJoy);
  ASSERT_NE(style, nullptr);
  EXPECT_DOUBLE_EQ(style->min_spacing_ms, joy["min_spacing_ms"].get<double>());
  EXPECT_DOUBLE_EQ(style->rebound, joy["rebound"].get<double>());
  ASSERT_EQ(style->joints.size(), joy["joints"].size());
  EXPECT_NE(lib.BeatStyleFor(Emotion::kAnger), nullptr);
  index_.erase("beats");
  EXPECT_EQ(FirstError(), "(none)");
  const Library bare = LoadLibrary(Index(), LoadRobotLimits(kFixture));
  for (Emotion e : kAllEmotions) EXPECT_EQ(bare.BeatStyleFor(e), nullptr) << EmotionName(e);
}

}  // namespace
}  // namespace gesture::animation
