// The review page in a real browser: `gesture render` writes review.html and timeline.png, Debian's headless
// Chromium opens the page with ?selftest (the page checks itself once the video's metadata has loaded and writes
// a JSON verdict into <pre id="selftest">, read back with --dump-dom), then takes a screenshot.
// Label `browser`; needs the `chromium` package (setup.sh installs it).
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>

#include "core/file_util.h"
#include "core/subprocess.h"
#include "image/image.h"
#include "support/gesture_cli.h"

namespace gesture {
namespace {

namespace fs = std::filesystem;

fs::path OutDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gesture_review_page_" + std::to_string(::getpid())) / name;
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The shipped baseline predictor, so the test does not depend on which trained model is installed.
ProcessResult Gesture(std::vector<std::string> args) {
  args.insert(args.end(), {"--model", "baseline"});
  return testing::Gesture(std::move(args));
}

nlohmann::json ReadJson(const fs::path& path) { return nlohmann::json::parse(ReadFile(path.string())); }

// Headless Chromium with its own profile folder (parallel tests must not share one), at most 60 s.
ProcessResult Chromium(const fs::path& dir, std::vector<std::string> args) {
  std::vector<std::string> argv = {"timeout",
                                   "60",
                                   "chromium",
                                   "--headless",
                                   "--no-sandbox",
                                   "--disable-gpu",
                                   "--disable-audio-output",
                                   "--mute-audio",
                                   "--hide-scrollbars",
                                   "--no-first-run",
                                   "--enable-logging=stderr",
                                   "--v=0",
                                   "--user-data-dir=" + (dir / "chromium-profile").string()};
  argv.insert(argv.end(), args.begin(), args.end());
  return RunProcess(argv, /*merge_stderr=*/true);
}

std::string Url(const fs::path& page, const std::string& query) { return "file://" + page.string() + query; }

std::string Unescape(std::string s) {
  for (const auto& [entity, c] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&amp;", "&"}}) {
    for (size_t at = s.find(entity); at != std::string::npos; at = s.find(entity, at + c.size()))
      s.replace(at, entity.size(), c);
  }
  return s;
}

// Opens the page with ?selftest and returns the verdict; fails the test when there is none.
nlohmann::json Selftest(const fs::path& dir, const fs::path& page, std::string* log) {
  // No --virtual-time-budget: virtual time runs ahead of the media pipeline on a busy machine. The DOM is dumped
  // at the load event, which the video delays until its first frame (or its error); the page writes the verdict
  // from loadedmetadata / error, before that.
  const ProcessResult run = Chromium(dir, {"--dump-dom", Url(page, "?selftest")});
  *log = run.output;
  EXPECT_EQ(run.exit_code, 0) << run.output;
  std::smatch m;
  if (!std::regex_search(run.output, m, std::regex("<pre id=\"selftest\">([^<]*)</pre>"))) {
    ADD_FAILURE() << "the page wrote no selftest verdict; chromium said:\n" << run.output;
    return nullptr;
  }
  return nlohmann::json::parse(Unescape(m[1]));
}

// What the page logged to the console (Chromium logs every console message as INFO:CONSOLE with its source).
std::vector<std::string> ConsoleLines(const std::string& log) {
  std::vector<std::string> lines;
  size_t begin = 0;
  while (begin < log.size()) {
    const size_t end = std::min(log.find('\n', begin), log.size());
    const std::string line = log.substr(begin, end - begin);
    if (line.find(":CONSOLE") != std::string::npos && line.find("review.html") != std::string::npos) {
      lines.push_back(line);
    }
    begin = end + 1;
  }
  return lines;
}

class ReviewPageTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!ProgramExists("chromium")) {
      FAIL() << "chromium not found: install Debian's chromium package (apt-get install chromium; setup.sh does), "
                "or leave this test out with ctest -LE browser";
    }
  }
};

TEST_F(ReviewPageTest, OpensInChromiumWithAPlayableVideoAndEveryGestureRow) {
  const auto t0 = std::chrono::steady_clock::now();
  const fs::path dir = OutDir("video");
  const fs::path out = dir / "render";
  const ProcessResult render = Gesture({"render", "--text", "The huge wave crashed on the tiny boat.", "--emotion",
                                        "surprise", "-o", out.string(), "--quality", "draft", "--size", "320x240"});
  ASSERT_EQ(render.exit_code, 0) << render.output;
  ASSERT_TRUE(fs::exists(out / "review.html"));
  ASSERT_TRUE(fs::exists(out / "timeline.png"));
  const nlohmann::json timing = ReadJson(out / "timing.json");
  const double duration_s = ReadJson(out / "words.json")["duration_ms"].get<double>() / 1000.0;
  ASSERT_GT(timing["gestures"].size(), 0u);
  const auto t1 = std::chrono::steady_clock::now();

  std::string log;
  const nlohmann::json verdict = Selftest(dir, out / "review.html", &log);
  ASSERT_TRUE(verdict.is_object());
  EXPECT_EQ(verdict["format"], "gesture-review-selftest/1");
  EXPECT_TRUE(verdict["errors"].empty()) << verdict.dump(2);
  EXPECT_TRUE(ConsoleLines(log).empty()) << log;
  const nlohmann::json& video = verdict["video"];
  ASSERT_TRUE(video["present"].get<bool>()) << verdict.dump(2);
  EXPECT_TRUE(video["error"].is_null()) << "Chromium cannot play the H.264/AAC video: " << verdict.dump(2);
  ASSERT_TRUE(video["finite"].get<bool>()) << verdict.dump(2);
  EXPECT_NEAR(video["duration"].get<double>(), duration_s, 0.2) << verdict.dump(2);
  EXPECT_EQ(video["width"], 320);
  EXPECT_EQ(video["can_play_h264_aac"], "probably");
  EXPECT_EQ(verdict["rows"].get<size_t>(), timing["gestures"].size());
  EXPECT_EQ(verdict["expected_rows"].get<size_t>(), timing["gestures"].size());
  EXPECT_TRUE(verdict["missing_rows"].empty()) << verdict.dump(2);
  // clicking the first row seeked the video to that gesture's measured stroke and moved the cursor there
  ASSERT_TRUE(verdict["seek"].is_object()) << verdict.dump(2);
  EXPECT_TRUE(verdict["seek"]["ok"].get<bool>()) << verdict.dump(2);
  const nlohmann::json& first = timing["gestures"][0];
  const double stroke_ms = first["frame_stroke_ms"].is_null() ? first["sim_stroke_ms"].get<double>()
                                                              : first["frame_stroke_ms"].get<double>();
  EXPECT_NEAR(verdict["seek"]["current_s"].get<double>(), stroke_ms / 1000.0, 0.01);
  EXPECT_TRUE(verdict["ok"].get<bool>()) << verdict.dump(2);
  const auto t2 = std::chrono::steady_clock::now();

  // the screenshot, at the first stroke
  const fs::path shot = dir / "review-screenshot.png";
  const ProcessResult capture =
      Chromium(dir, {"--virtual-time-budget=3000", "--window-size=1280,1100", "--screenshot=" + shot.string(),
                     Url(out / "review.html", "?t=" + std::to_string(stroke_ms / 1000.0))});
  ASSERT_EQ(capture.exit_code, 0) << capture.output;
  const image::Image png = image::ReadPng(shot.string());
  EXPECT_EQ(png.width, 1280);
  EXPECT_EQ(png.height, 1100);
  // a rendered page, not a blank one: many distinct colours
  std::vector<bool> seen(1 << 15, false);
  int distinct = 0;
  for (size_t i = 0; i + 2 < png.rgb.size(); i += 3) {
    const int key = (png.rgb[i] >> 3) << 10 | (png.rgb[i + 1] >> 3) << 5 | (png.rgb[i + 2] >> 3);
    if (!seen[key]) {
      seen[key] = true;
      ++distinct;
    }
  }
  EXPECT_GT(distinct, 200);
  const auto t3 = std::chrono::steady_clock::now();
  auto s = [](auto a, auto b) { return std::chrono::duration<double>(b - a).count(); };
  std::printf("render %.1f s, selftest %.1f s, screenshot %.1f s (%s)\n", s(t0, t1), s(t1, t2), s(t2, t3),
              shot.c_str());
}

TEST_F(ReviewPageTest, WithoutVideoThePageSaysSoAndStillWorks) {
  const fs::path dir = OutDir("no_video");
  const fs::path out = dir / "render";
  const ProcessResult render = Gesture(
      {"render", "--text", "We climbed a huge mountain.", "--emotion", "joy", "-o", out.string(), "--no-video"});
  ASSERT_EQ(render.exit_code, 0) << render.output;
  std::string log;
  const nlohmann::json verdict = Selftest(dir, out / "review.html", &log);
  ASSERT_TRUE(verdict.is_object());
  EXPECT_FALSE(verdict["video"]["present"].get<bool>()) << verdict.dump(2);
  EXPECT_TRUE(verdict["video"]["notice"].get<bool>()) << verdict.dump(2);
  EXPECT_TRUE(verdict["errors"].empty()) << verdict.dump(2);
  EXPECT_TRUE(ConsoleLines(log).empty()) << log;
  const size_t gestures = ReadJson(out / "timing.json")["gestures"].size();
  ASSERT_GT(gestures, 0u);
  EXPECT_EQ(verdict["rows"], gestures);
  EXPECT_TRUE(verdict["ok"].get<bool>()) << verdict.dump(2);
}

// The selftest can fail: a page whose video file is gone reports the load error instead of passing.
TEST_F(ReviewPageTest, AMissingVideoFailsTheSelftest) {
  const fs::path dir = OutDir("broken");
  const fs::path out = dir / "render";
  const ProcessResult render = Gesture({"render", "--text", "We climbed a huge mountain.", "--emotion", "joy", "-o",
                                        out.string(), "--quality", "draft", "--size", "160x120"});
  ASSERT_EQ(render.exit_code, 0) << render.output;
  fs::remove(out / "video.mp4");
  std::string log;
  const nlohmann::json verdict = Selftest(dir, out / "review.html", &log);
  ASSERT_TRUE(verdict.is_object());
  EXPECT_FALSE(verdict["ok"].get<bool>()) << verdict.dump(2);
  EXPECT_FALSE(verdict["video"]["error"].is_null()) << verdict.dump(2);
}

}  // namespace
}  // namespace gesture
