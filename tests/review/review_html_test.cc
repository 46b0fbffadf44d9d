#include "review/review_html.h"

#include <gtest/gtest.h>

#include <regex>

#include "report/test_timing.h"
#include "review/timeline_layout.h"
#include "review_fixture.h"

namespace gesture::review {
namespace {

using testing::SmallRender;
using testing::SmallRenderWithBeats;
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

// A gesture whose clip the mapping remapped (timeline.json's authored_for) says so in its row and its tooltip;
// the other gestures read as before.
TEST(ReviewHtmlTest, ARemappedClipIsNotedForItsGesture) {
  RenderJson in = SmallRender();
  in.timeline["gestures"][1]["bin"] = "mid";
  in.timeline["gestures"][1]["authored_for"] = {{"emotion", "joy"}, {"bin", "high"}};
  const std::string html = ReviewHtml(ReviewDataFromJson(in, {.mapping = "joy-mid-high", .video = "video.mp4"}));
  EXPECT_NE(html.find("<td class=\"text\">joy_high <small>(mid, 0.90)</small> <small class=\"remapped\">remapped: "
                      "(authored for joy/high)</small></td>"),
            std::string::npos);
  EXPECT_NE(html.find("<title>joy_high (authored for joy/high) on '&lt;huge&gt;': onset"), std::string::npos);
  EXPECT_EQ(Count(html, "authored for"), 2u) << "only the remapped gesture";
  EXPECT_EQ(ReviewHtml(Data()).find("authored for"), std::string::npos);
}

TEST(ReviewHtmlTest, SameInputsSameBytes) {
  const std::string a = ReviewHtml(Data());
  const std::string b = ReviewHtml(ReviewDataFromJson(SmallRender(), {.mapping = "haru-basic", .video = "video.mp4"}));
  EXPECT_EQ(a, b);
  RenderJson moved = SmallRender();
  moved.timing["gestures"][0]["sim_stroke_ms"] = 141.0;
  EXPECT_NE(a, ReviewHtml(ReviewDataFromJson(moved, {.mapping = "haru-basic", .video = "video.mp4"})));
}

// The beat lane: one marker per beat at its event, a stem up or down from the lane's zero line by its amplitude's
// sign, its length relative to the largest amplitude, and a tooltip with the beat's numbers.
TEST(ReviewHtmlTest, DrawsOneMarkerPerBeatWithItsTooltip) {
  const ReviewData data = ReviewDataFromJson(SmallRenderWithBeats(), {.mapping = "haru-basic", .video = "video.mp4"});
  const std::string html = ReviewHtml(data);
  const TimelineLayout l = LayoutTimeline(data);
  const std::string mid = std::to_string(l.beats_mid());
  EXPECT_EQ(Count(html, "<g class=\"beat\""), 3u);
  EXPECT_NE(html.find("<text class=\"track-name\" x=\"8\" y=\"" + std::to_string(l.beats_mid() + 4) +
                      "\">beats</text>\n<line class=\"beat-base\" x1=\"70\" x2=\"1264\" y1=\"" + mid + "\" y2=\"" +
                      mid + "\"/>"),
            std::string::npos)
      << html;
  // 750 ms on a 3000 ms axis from x 70 to 1264: x 368.5; the largest amplitude reaches 13 px up
  EXPECT_NE(
      html.find("<g class=\"beat\" data-time-ms=\"750.0\"><title>beat at 750.0 ms (commanded 667.0 ms): "
                "neck_pitch +0.060 rad (neck_roll +0.030), stress, strength 0.90, on &#39;a&#39;</title>"
                "<rect class=\"beat-hit\" x=\"364.5\" y=\"" +
                std::to_string(l.beats_top) + "\" width=\"8\" height=\"30\"/><line x1=\"368.5\" x2=\"368.5\" y1=\"" +
                mid + "\" y2=\"" + std::to_string(l.beats_mid() - 13) + ".0\"/><circle cx=\"368.5\" cy=\"" +
                std::to_string(l.beats_mid() - 13) + ".0\" r=\"2.5\"/></g>"),
      std::string::npos)
      << html;
  // half the largest amplitude, negative: 6.5 px down; in a pause
  EXPECT_NE(html.find("<title>beat at 1350.0 ms (commanded 1267.0 ms): neck_pitch -0.030 rad (neck_roll -0.015), "
                      "onset, strength 0.50, in a pause</title>"),
            std::string::npos);
  EXPECT_NE(html.find("y1=\"" + mid + "\" y2=\"" + std::to_string(l.beats_mid() + 6) + ".5\"/>"), std::string::npos);
  EXPECT_NE(html.find("word, strength 0.25, on &#39;mountain&#39;</title>"), std::string::npos);
  // its legend entry and style
  EXPECT_NE(html.find("<span><i class=\"l-beat\"></i>beat (up: + amplitude, down: &minus;)</span>"), std::string::npos);
  EXPECT_NE(html.find("svg .beat line { stroke: #6a4fb0; stroke-width: 2; }"), std::string::npos);
  EXPECT_EQ(Count(html, "<style>"), 1u);
}

TEST(ReviewHtmlTest, BeatTextIsEscaped) {
  RenderJson in = SmallRenderWithBeats();
  in.timeline["beats"][0]["joint"] = "neck<b>";
  in.timeline["beats"][0]["joints"] = {{"neck<b>", 0.06}, {"roll\"&", 0.03}};
  const std::string html = ReviewHtml(ReviewDataFromJson(in));
  EXPECT_EQ(html.find("neck<b>"), std::string::npos);
  EXPECT_NE(html.find("neck&lt;b&gt; +0.060 rad (roll&quot;&amp; +0.030)"), std::string::npos) << html;
}

// The summary's beat count and rate, and each synchrony score with its chance level and the lift over it.
TEST(ReviewHtmlTest, SummaryShowsTheBeatsAndTheSynchronyScoresOverChance) {
  const std::string html = ReviewHtml(ReviewDataFromJson(SmallRenderWithBeats()));
  EXPECT_NE(html.find("<dt>frame period</dt><dd>33.3 ms</dd>\n"
                      "<dt>beat layer</dt><dd>each beat commanded 83.0 ms before its event (actuator lag); 2 events "
                      "skipped inside iconic gestures</dd>\n"
                      "<dt>beats</dt><dd>3 (1.00 per second)</dd>\n"
                      "<dt>Beat Consistency</dt><dd>0.610 (chance 0.548, lift +0.062)</dd>\n"
                      "<dt>BeatAlign</dt><dd>0.652 (chance 0.543, lift +0.109)</dd>\n</dl>"),
            std::string::npos)
      << html;
  // each figure only when timing.json has it: scores without their chance level (files written before it) and a
  // count without its rate
  RenderJson in = SmallRenderWithBeats();
  in.timing["summary"].erase("beat_align_control");
  in.timing["summary"].erase("beat_consistency_control");
  in.timing["summary"].erase("beats_per_second");
  const std::string partial = ReviewHtml(ReviewDataFromJson(in));
  EXPECT_NE(partial.find("<dt>beats</dt><dd>3</dd>\n</dl>"), std::string::npos) << partial;
  EXPECT_EQ(partial.find("BeatAlign"), std::string::npos);
  EXPECT_EQ(partial.find("Beat Consistency"), std::string::npos);
}

// A render without a beat layer (made before it, --no-beats, no beat style) gets the page it had before.
TEST(ReviewHtmlTest, WithoutABeatLayerThePageHasNoBeatLane) {
  const std::string before = ReviewHtml(Data());
  for (const char* beat_text : {"beat", "Beat", "lift"})
    EXPECT_EQ(before.find(beat_text), std::string::npos) << beat_text;
  RenderJson off = SmallRender();
  off.timeline["beat_layer"] = nullptr;
  off.timeline["beats"] = nlohmann::json::array();
  EXPECT_EQ(ReviewHtml(ReviewDataFromJson(off, {.mapping = "haru-basic", .video = "video.mp4"})), before);
  // a layer that chose no beat still has its (empty) lane and its row
  off.timeline["beat_layer"] = {{"lag_ms", 50.0}, {"suppressed", 4}};
  const std::string empty = ReviewHtml(ReviewDataFromJson(off));
  EXPECT_NE(empty.find(">beats</text>"), std::string::npos);
  EXPECT_EQ(Count(empty, "<g class=\"beat\""), 0u);
  EXPECT_NE(empty.find("4 events skipped inside iconic gestures"), std::string::npos);
}

TEST(ReviewHtmlTest, NoGestures) {
  const RenderJson in = SmallRenderWithoutGestures();
  const std::string html = ReviewHtml(ReviewDataFromJson(in, {.video = "video.mp4"}));
  EXPECT_EQ(Count(html, "<tr class=\"gesture "), 0u);
  EXPECT_NE(html.find("No gesture was scheduled"), std::string::npos);
}

}  // namespace
}  // namespace gesture::review
