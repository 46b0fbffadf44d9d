// The regression runner on real renders: the shipped suite matches its goldens, and on a small suite --update
// writes goldens that the next run matches, while a moved time, a vanished golden gesture and a changed frame
// are each reported by word and clip, with a diff PNG for the frame.
#include "regress/regress.h"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <filesystem>

#include "core/file_util.h"
#include "image/image.h"
#include "report/timing_report.h"
#include "support/temp_dir.h"

namespace gesture::regress {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

bool Contains(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& line : lines) {
    if (line.find(part) != std::string::npos) return true;
  }
  return false;
}

// "'wave' (word 4, clip anger_high)", as the findings name a gesture.
std::string Who(const json& g) {
  std::string out = "'";
  out += g["word"].get<std::string>();
  out += "' (word ";
  out += std::to_string(g["word_index"].get<int>());
  out += ", clip ";
  out += g["clip"].get<std::string>();
  out += ")";
  return out;
}

std::string Joined(const std::vector<std::string>& lines) {
  std::string out;
  for (const auto& l : lines) out += l + "\n";
  return out;
}

TEST(RegressTest, ShippedSuiteMatchesItsGoldens) {
  const std::string out = gesture::testing::TempDir("regress");
  const RegressResult r =
      RunRegression({.suite_dir = std::string(GESTURE_SOURCE_ROOT) + "/renders/regression", .output_dir = out});
  EXPECT_TRUE(r.pass());
  EXPECT_GE(r.cases.size(), 10u);
  for (const CaseResult& c : r.cases) {
    EXPECT_TRUE(c.pass()) << c.id << ": " << c.error << "\n" << Joined(c.findings);
    // Every case plays something: iconic gestures, or (the beat-layer cases) beats.
    const report::TimingReport played = report::ReadTimingReport(out + "/" + c.id + "/timing.json");
    EXPECT_TRUE(c.gestures > 0 || (played.beats && !played.beats->empty())) << c.id;
    EXPECT_EQ(c.frames_compared, c.gestures) << c.id;
    EXPECT_FALSE(fs::exists(out + "/" + c.id + "/diff")) << c.id;
  }
  EXPECT_TRUE(fs::exists(out + "/regress.json"));
  std::printf("shipped suite: %zu cases, %d gestures, %.1f s\n", r.cases.size(), r.gestures, r.wall_seconds);
}

TEST(RegressTest, UpdateThenCompareReportsWhatMoved) {
  const std::string suite = gesture::testing::TempDir("regress");
  gesture::testing::WriteBytes(suite + "/suite.json", R"({"format": "gesture-regression-suite/1",
    "render": {"model": "baseline", "size": "160x120", "quality": "draft"},
    "cases": [{"id": "wave", "emotion": "anger", "text": "I saw a huge wave, and then after a while a tiny boat came by."}]})");
  const std::string out = suite + "/out";

  // No golden yet: a finding, and --update creates it.
  RegressResult r = RunRegression({.suite_dir = suite, .output_dir = out, .log = nullptr});
  ASSERT_EQ(r.cases.size(), 1u);
  EXPECT_FALSE(r.pass());
  EXPECT_TRUE(Contains(r.cases[0].findings, "no golden")) << Joined(r.cases[0].findings);
  r = RunRegression({.suite_dir = suite, .output_dir = out, .update = true, .log = nullptr});
  ASSERT_TRUE(r.pass()) << r.cases[0].error;
  ASSERT_TRUE(r.cases[0].golden_written);
  ASSERT_GE(r.cases[0].gestures, 2);
  const std::string golden_path = suite + "/wave/timing.json";
  json golden = json::parse(ReadFile(golden_path));
  const json first = golden["gestures"][0];
  const std::string frame = suite + "/wave/frames/" +
                            StrokeFrameName(first["word_index"].get<int>(), first["word"].get<std::string>());
  ASSERT_TRUE(fs::exists(frame));

  r = RunRegression({.suite_dir = suite, .output_dir = out, .log = nullptr});
  EXPECT_TRUE(r.pass()) << Joined(r.cases[0].findings);  // deterministic: the same render again
  EXPECT_EQ(r.cases[0].frames_compared, r.cases[0].gestures);

  // Edit the golden: the first gesture started 100 ms later, the last one is gone, the first frame changed.
  golden["gestures"][0]["start_ms"] = first["start_ms"].get<double>() + 100.0;
  const json last = golden["gestures"].back();
  golden["gestures"].erase(golden["gestures"].size() - 1);
  golden["summary"]["gestures"] = golden["gestures"].size();
  WriteFileAtomic(golden_path, golden.dump(2));
  image::Image img = image::ReadPng(frame);
  for (int y = 0; y < img.height / 2; ++y)
    for (int x = 0; x < img.width / 2; ++x) img.row(y)[x * 3] = static_cast<uint8_t>(255 - img.row(y)[x * 3]);
  image::WritePng(frame, img);

  r = RunRegression({.suite_dir = suite, .output_dir = out, .log = nullptr});
  EXPECT_FALSE(r.pass());
  const auto& findings = r.cases[0].findings;
  const std::string who = Who(first);
  EXPECT_TRUE(Contains(findings, who + ": start_ms moved -100.0 ms")) << Joined(findings);
  EXPECT_TRUE(Contains(findings, Who(last) + ": gesture appeared")) << Joined(findings);
  EXPECT_TRUE(Contains(findings, who + ": stroke frame at ")) << Joined(findings);
  EXPECT_TRUE(fs::exists(out + "/wave/diff/" + fs::path(frame).filename().string()));
  const json report = json::parse(ReadFile(out + "/regress.json"));
  EXPECT_FALSE(report["pass"].get<bool>());
  EXPECT_EQ(report["cases"][0]["findings"].size(), findings.size());

  // --update takes the new run as the golden again.
  r = RunRegression({.suite_dir = suite, .output_dir = out, .update = true, .log = nullptr});
  EXPECT_TRUE(r.pass());
  EXPECT_TRUE(RunRegression({.suite_dir = suite, .output_dir = out, .log = nullptr}).pass());
}

}  // namespace
}  // namespace gesture::regress
