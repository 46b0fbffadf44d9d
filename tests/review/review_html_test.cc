#include "review/review_html.h"

#include <gtest/gtest.h>

#include <regex>

#include "report/test_timing.h"
#include "review_fixture.h"

namespace gesture::review {
namespace {

using testing::SmallRender;
using testing::SmallRenderWithoutGestures;

size_t Count(const std::string& haystack, const std::string& needle) {
  size_t n = 0;
  for (size_t at = haystack.find(needle); at != std::string::npos; at = haystack.find(needle, at + 1)) ++n;
  return n;
}

ReviewData Data(const std::string& video = "video.mp4") {
  return ReviewDataFromJson(SmallRender(), {.mapping = "haru-basic", .video = video});
}

TEST(ReviewHtmlTest, EscapesText) {
  EXPECT_EQ(EscapeHtml("a<b>&\"c\"'d'"), "a&lt;b&gt;&amp;&quot;c&quot;&#39;d&#39;");
  EXPECT_EQ(EscapeHtml("caf\xC3\xA9"), "caf\xC3\xA9");
}

TEST(ReviewHtmlTest, OneRowPerGestureWithItsNumbers) {
  const std::string html = ReviewHtml(Data());
  EXPECT_EQ(Count(html, "<tr class=\"gesture "), 3u);
  EXPECT_NE(html.find("<tr class=\"gesture band-tight\" id=\"g0\" data-word-index=\"1\" data-stroke-ms=\"145.0\""),
            std::string::npos);
  EXPECT_NE(html.find("<tr class=\"gesture band-miss\" id=\"g2\" data-word-index=\"5\" data-stroke-ms=\"2620.0\""),
            std::string::npos);
  // word, onset, planned, sim stroke, frame stroke, delta, band, clip
  EXPECT_NE(
      html.find("<td class=\"text word\">&lt;huge&gt;</td><td>800.0</td><td>720.0</td><td>950.0</td><td>960.0</td>"
                "<td>150.0</td><td class=\"text band\"><span>lenient</span></td><td class=\"text\">joy_high"),
      std::string::npos);
  EXPECT_NE(html.find("<td>2620.0</td><td>-</td><td>620.0</td>"), std::string::npos);  // no frame stroke
  // one bar per gesture on the timeline, and the summary
  EXPECT_EQ(Count(html, "<g class=\"gesture band-"), 3u);
  EXPECT_EQ(Count(html, "<g class=\"word"), 6u);
  EXPECT_NE(html.find("3 gestures: 1 tight, 1 lenient, 1 miss, FAIL"), std::string::npos);
  EXPECT_NE(html.find("<dt>predictor</dt><dd>lexical-baseline</dd>"), std::string::npos);
  EXPECT_NE(html.find("<dt>mapping</dt><dd>haru-basic</dd>"), std::string::npos);
  EXPECT_NE(html.find("<dt>emotion</dt><dd>joy</dd>"), std::string::npos);
}

TEST(ReviewHtmlTest, ListsDroppedGesturesWithTheirReasons) {
  const std::string html = ReviewHtml(Data());
  EXPECT_NE(html.find("Dropped gestures (1)"), std::string::npos);
  EXPECT_NE(html.find("<li><b>tall</b> (word 4, onset 1400.0 ms, joy_mid): &#39;&lt;huge&gt;&#39; (intensity 90%) is "
                      "still playing <span class=\"reason-id\">[overlap_weaker]</span></li>"),
            std::string::npos);
}

// The delivered video's check: a table with one row per criterion and the failures, only when timing.json has it.
TEST(ReviewHtmlTest, ShowsTheDeliveredVideoCheck) {
  EXPECT_EQ(ReviewHtml(Data()).find("id=\"video-check\""), std::string::npos) << "a timing.json without one";
  RenderJson in = SmallRender();
  in.timing["video"] = report::fixture::VideoSection(/*pass=*/false);
  const std::string html = ReviewHtml(ReviewDataFromJson(in, {.video = "video.mp4"}));
  EXPECT_NE(html.find("<section id=\"video-check\">\n<h2>Delivered video: FAIL</h2>"), std::string::npos) << html;
  EXPECT_NE(html.find("<tr class=\"band-tight\"><td class=\"text\">audio/video start offset</td><td>0.00 ms</td>"
                      "<td>&plusmn;1.0 ms</td><td class=\"text band\"><span>pass</span></td></tr>"),
            std::string::npos);
  EXPECT_NE(html.find("<tr class=\"band-miss\"><td class=\"text\">audio lag against speech.wav</td><td>40.00 ms "
                      "(correlation 0.998)</td><td>&plusmn;1.0 ms</td>"),
            std::string::npos);
  EXPECT_NE(html.find("<td>178</td><td>178 rendered</td>"), std::string::npos);
  EXPECT_NE(html.find("<td>6 of 35</td><td>80% within 23.2 ms</td>"), std::string::npos);
  EXPECT_NE(html.find("<li>only 6 of 35 speech.wav onsets have an onset in the video&#39;s audio within 23.2 ms "
                      "(limit 80%)</li>"),
            std::string::npos);
}

TEST(ReviewHtmlTest, NoInputTextReachesThePageUnescaped) {
  RenderJson in = SmallRender();
  in.timeline["gestures"][0]["clip"] = "<script>alert(1)</script>";
  in.timing["gestures"][0]["clip"] = "<script>alert(1)</script>";
  in.timeline["dropped"][0]["reason"] = "</li><img src=x onerror=alert(2)>";
  in.timeline["emotion"] = "joy\"><b>";
  in.prediction["model"] = "</script><script>alert(3)</script>";
  const std::string html = ReviewHtml(ReviewDataFromJson(in, {.video = "video.mp4"}));
  EXPECT_EQ(html.find("<script>alert"), std::string::npos);
  EXPECT_EQ(html.find("<img"), std::string::npos);
  EXPECT_EQ(html.find("\"><b>"), std::string::npos);
  EXPECT_EQ(html.find("<huge>"), std::string::npos);
  EXPECT_NE(html.find("&lt;script&gt;alert(1)&lt;/script&gt;"), std::string::npos);
  // the embedded data cannot close its <script> either
  EXPECT_EQ(Count(html, "</script>"), 3u);  // error hook, data, main script
  EXPECT_NE(html.find("\\u003cscript\\u003ealert(1)"), std::string::npos);
}

TEST(ReviewHtmlTest, SelfContained) {
  const std::string html = ReviewHtml(Data());
  EXPECT_EQ(html.find("http://"), std::string::npos);
  EXPECT_EQ(html.find("https://"), std::string::npos);
  EXPECT_EQ(html.find("<link"), std::string::npos);
  EXPECT_EQ(html.find("@import"), std::string::npos);
  EXPECT_EQ(html.find("url("), std::string::npos);
  // the only resource reference is the video beside the page
  const std::regex reference(R"((src|href)\s*=\s*"([^"]*)\")");
  std::vector<std::string> refs;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), reference); it != std::sregex_iterator(); ++it) {
    refs.push_back((*it)[2]);
  }
  ASSERT_EQ(refs.size(), 1u);
  EXPECT_EQ(refs[0], "video.mp4");
  EXPECT_EQ(Count(html, "<style>"), 1u);
  EXPECT_EQ(Count(html, "<script"), 3u);
  EXPECT_EQ(html.find("<script src"), std::string::npos);
}

TEST(ReviewHtmlTest, WithoutAVideoSaysSo) {
  const std::string html = ReviewHtml(Data(""));
  EXPECT_EQ(html.find("<video"), std::string::npos);
  EXPECT_EQ(html.find("video.mp4"), std::string::npos);
  EXPECT_NE(html.find("id=\"no-video\""), std::string::npos);
  EXPECT_NE(html.find("This render has no video"), std::string::npos);
  EXPECT_NE(html.find("\"video\":null"), std::string::npos);
  EXPECT_EQ(Count(html, "<tr class=\"gesture "), 3u);
}

TEST(ReviewHtmlTest, SameInputsSameBytes) {
  const std::string a = ReviewHtml(Data());
  const std::string b = ReviewHtml(ReviewDataFromJson(SmallRender(), {.mapping = "haru-basic", .video = "video.mp4"}));
  EXPECT_EQ(a, b);
  RenderJson moved = SmallRender();
  moved.timing["gestures"][0]["sim_stroke_ms"] = 141.0;
  EXPECT_NE(a, ReviewHtml(ReviewDataFromJson(moved, {.mapping = "haru-basic", .video = "video.mp4"})));
}

TEST(ReviewHtmlTest, NoGestures) {
  const RenderJson in = SmallRenderWithoutGestures();
  const std::string html = ReviewHtml(ReviewDataFromJson(in, {.video = "video.mp4"}));
  EXPECT_EQ(Count(html, "<tr class=\"gesture "), 0u);
  EXPECT_NE(html.find("No gesture was scheduled"), std::string::npos);
}

}  // namespace
}  // namespace gesture::review
