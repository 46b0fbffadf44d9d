#include "review/review_html.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "review/review_beats.h"
#include "review/timeline_layout.h"

namespace gesture::review {
namespace {

// Fixed-point number for SVG coordinates and data attributes.
std::string Num(double v, int decimals = 1) {
  char buf[48];
  if (std::fabs(v) < 0.5 * std::pow(10.0, -decimals)) v = 0.0;
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

// JSON that may sit inside <script>: "<", ">" and "&" only occur inside strings, where \u escapes mean the same.
std::string ScriptJson(const nlohmann::json& j) {
  const std::string text = j.dump();
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    if (c == '<') out += "\\u003c";
    else if (c == '>') out += "\\u003e";
    else if (c == '&') out += "\\u0026";
    else out += c;
  }
  return out;
}

// Cuts a label to about `max_px` at the SVG label font (~6.6 px per character), counting UTF-8 code points.
std::string CutLabel(const std::string& text, double max_px) {
  const size_t max_chars = max_px <= 0 ? 0 : static_cast<size_t>(max_px / 6.6);
  size_t chars = 0;
  for (size_t i = 0; i < text.size(); ++i) chars += (static_cast<unsigned char>(text[i]) & 0xC0) != 0x80;
  if (chars <= max_chars) return text;
  if (max_chars < 2) return "";
  std::string out;
  size_t kept = 0;
  for (size_t i = 0; i < text.size(); ++i) {
    const bool lead = (static_cast<unsigned char>(text[i]) & 0xC0) != 0x80;
    if (lead && ++kept > max_chars - 1) break;
    out += text[i];
  }
  return out + "\xE2\x80\xA6";  // ellipsis
}

constexpr const char* kStyle = R"CSS(
:root { --tight: #2e9d4a; --lenient: #e0a020; --miss: #d03030; --none: #8a8a8a; --ink: #23282e; --muted: #68707a; }
* { box-sizing: border-box; }
body { margin: 0; font: 14px/1.4 system-ui, -apple-system, "Segoe UI", Roboto, "DejaVu Sans", sans-serif; color: var(--ink); background: #f4f5f7; }
header { background: #202830; color: #eef1f4; padding: 12px 20px; }
header h1 { margin: 0 0 4px; font-size: 18px; font-weight: 600; }
header .utterance { margin: 0 0 8px; font-size: 16px; }
.badges span { display: inline-block; margin: 0 6px 4px 0; padding: 2px 8px; border-radius: 10px; background: #3a4652; font-size: 13px; }
.badges .pass { background: var(--tight); } .badges .fail { background: var(--miss); }
main { max-width: 1320px; margin: 0 auto; padding: 12px 20px 24px; }
section { background: #fff; border-radius: 6px; padding: 12px 16px; margin: 0 0 12px; box-shadow: 0 1px 2px rgba(0,0,0,.08); }
h2 { font-size: 15px; margin: 0 0 8px; }
#player { display: flex; flex-direction: column; align-items: center; }
#video { max-width: 100%; max-height: 60vh; background: #000; }
.no-video { padding: 28px 20px; background: #eceef1; border: 1px dashed #9aa3ad; border-radius: 4px; color: var(--muted); width: 100%; text-align: center; }
#clock { font-variant-numeric: tabular-nums; color: var(--muted); margin-top: 4px; }
#timeline svg { width: 100%; height: auto; display: block; cursor: crosshair; user-select: none; }
svg text { font: 11px "DejaVu Sans Mono", monospace; fill: var(--ink); }
svg .track-name { fill: var(--muted); }
svg .word rect { fill: #dee4ee; stroke: #78889f; stroke-width: 1; }
svg .word.gesture-word rect { fill: #b8c6de; }
svg .word.active rect { fill: #ffe58a; }
svg .word-tie { stroke: #78889f; stroke-width: 1; }
svg .tight-window { fill: #d6f0d6; }
svg .bar { stroke-width: 1.5; }
svg .gesture { cursor: pointer; }
svg .gesture.active .bar { stroke-width: 3; }
svg .band-tight .bar { fill: #abd8b7; stroke: var(--tight); }
svg .band-lenient .bar { fill: #f3d9a6; stroke: var(--lenient); }
svg .band-miss .bar { fill: #ecacac; stroke: var(--miss); }
svg .band-none .bar { fill: #d0d0d0; stroke: var(--none); }
svg .onset { stroke: #6e6e6e; stroke-dasharray: 3 3; }
svg .planned { stroke: #2060d0; stroke-width: 2; } svg .planned-mark { fill: #2060d0; }
svg .sim { stroke: #141414; stroke-width: 2; } svg .sim-mark { fill: #141414; }
svg .frame { stroke: #c02090; stroke-width: 1; } svg .frame-mark { fill: #c02090; }
svg .dropped { stroke: #969696; stroke-width: 2; }
svg .axis { stroke: var(--ink); }
svg #cursor { stroke: #e03c00; stroke-width: 2; pointer-events: none; }
.legend { display: flex; flex-wrap: wrap; gap: 14px; margin-top: 6px; color: var(--muted); font-size: 12px; }
.legend i { display: inline-block; width: 12px; height: 10px; margin-right: 4px; vertical-align: -1px; border: 1px solid transparent; }
.legend .l-tight { background: #abd8b7; border-color: var(--tight); } .legend .l-lenient { background: #f3d9a6; border-color: var(--lenient); }
.legend .l-miss { background: #ecacac; border-color: var(--miss); } .legend .l-window { background: #d6f0d6; }
.legend .l-planned { background: #2060d0; width: 3px; } .legend .l-sim { background: #141414; width: 3px; }
.legend .l-frame { background: #c02090; width: 8px; height: 8px; transform: rotate(45deg); } .legend .l-cursor { background: #e03c00; width: 3px; }
table { border-collapse: collapse; width: 100%; font-variant-numeric: tabular-nums; }
th, td { padding: 4px 8px; border-bottom: 1px solid #e3e6ea; text-align: right; white-space: nowrap; }
th { font-weight: 600; color: var(--muted); font-size: 12px; }
th.text, td.text { text-align: left; }
tr.gesture { cursor: pointer; }
tr.gesture:hover { background: #f0f4fa; }
tr.gesture.active { background: #fff4c2; }
td.band span { display: inline-block; min-width: 56px; text-align: center; padding: 1px 6px; border-radius: 8px; color: #fff; }
.band-tight td.band span { background: var(--tight); } .band-lenient td.band span { background: var(--lenient); }
.band-miss td.band span { background: var(--miss); } .band-none td.band span { background: var(--none); }
dl { display: grid; grid-template-columns: max-content 1fr; gap: 2px 16px; margin: 0; }
dt { color: var(--muted); } dd { margin: 0; }
#dropped li { margin-bottom: 2px; } .reason-id { color: var(--muted); font-family: monospace; }
.hint { color: var(--muted); font-size: 12px; margin: 4px 0 0; }
#selftest { white-space: pre-wrap; font-size: 11px; }
)CSS";

// Runs first: collects errors (script errors, failed loads, rejected promises, console.error) for the selftest.
constexpr const char* kErrorHook = R"JS(
window.__reviewErrors = [];
window.addEventListener('error', function (e) {
  var what = e.message || (e.target && e.target.tagName ? e.target.tagName.toLowerCase() + ' could not be loaded' : 'error');
  window.__reviewErrors.push('error: ' + what);
}, true);
window.addEventListener('unhandledrejection', function (e) { window.__reviewErrors.push('unhandled rejection: ' + String(e.reason)); });
(function () {
  var original = console.error;
  console.error = function () {
    window.__reviewErrors.push('console.error: ' + Array.prototype.map.call(arguments, String).join(' '));
    return original.apply(console, arguments);
  };
})();
)JS";

constexpr const char* kScript = R"JS(
(function () {
  'use strict';
  var data = JSON.parse(document.getElementById('review-data').textContent);
  var video = document.getElementById('video');
  var svg = document.getElementById('timeline-svg');
  var cursor = document.getElementById('cursor');
  var clock = document.getElementById('clock');
  var rows = Array.prototype.slice.call(document.querySelectorAll('#offsets tr.gesture'));
  var bars = Array.prototype.slice.call(svg.querySelectorAll('g.gesture'));
  var words = Array.prototype.slice.call(svg.querySelectorAll('g.word'));

  function xOf(t) { return data.plot_left + (data.plot_right - data.plot_left) * (t * 1000 / data.duration_ms); }
  function show(t) {
    var x = xOf(t).toFixed(1);
    cursor.setAttribute('x1', x);
    cursor.setAttribute('x2', x);
    clock.textContent = t.toFixed(3) + ' s';
    var ms = t * 1000;
    data.gestures.forEach(function (g, i) {
      var on = ms >= g.start_ms && ms < g.end_ms;
      if (rows[i]) rows[i].classList.toggle('active', on);
      if (bars[i]) bars[i].classList.toggle('active', on);
    });
    data.words.forEach(function (w, i) { if (words[i]) words[i].classList.toggle('active', ms >= w.start_ms && ms < w.end_ms); });
  }
  function seek(t) {
    t = Math.max(0, Math.min(t, data.duration_ms / 1000));
    if (video) {
      video.pause();
      video.currentTime = t;
    }
    show(t);
  }
  if (video) {
    var tick = function () { show(video.currentTime); if (!video.paused && !video.ended) requestAnimationFrame(tick); };
    video.addEventListener('play', function () { requestAnimationFrame(tick); });
    video.addEventListener('timeupdate', function () { show(video.currentTime); });
    video.addEventListener('seeked', function () { show(video.currentTime); });
  }
  rows.forEach(function (row, i) {
    var go = function () { seek(data.gestures[i].stroke_ms / 1000); };
    row.addEventListener('click', go);
    row.addEventListener('keydown', function (e) { if (e.key === 'Enter' || e.key === ' ') { e.preventDefault(); go(); } });
  });
  svg.addEventListener('click', function (e) {
    var bar = e.target.closest ? e.target.closest('g.gesture') : null;
    if (bar) { seek(data.gestures[+bar.getAttribute('data-index')].stroke_ms / 1000); return; }
    var p = svg.createSVGPoint();
    p.x = e.clientX; p.y = e.clientY;
    var q = p.matrixTransform(svg.getScreenCTM().inverse());
    seek((q.x - data.plot_left) / (data.plot_right - data.plot_left) * data.duration_ms / 1000);
  });
  show(0);

  var start = /[?&]t=([0-9]+(?:\.[0-9]*)?)/.exec(location.search);
  if (start) {
    var at = parseFloat(start[1]);
    if (video && video.readyState < 1) video.addEventListener('loadedmetadata', function () { seek(at); }, { once: true });
    else seek(at);
  }
  if (/[?&]selftest(?:[=&]|$)/.test(location.search)) selftest();

  // Checks the page in a real browser: no errors, a playable video with a finite duration, one row per gesture,
  // and a row click that seeks the video to the stroke and moves the cursor there. Writes a JSON verdict.
  function selftest() {
    var verdict = { format: data.selftest_format, errors: window.__reviewErrors, expected_rows: data.gestures.length,
                    rows: rows.length, missing_rows: [], video: null, seek: null };
    data.gestures.forEach(function (g, i) {
      var row = document.getElementById('g' + i);
      var word = row ? row.querySelector('td.word') : null;
      if (!row || +row.getAttribute('data-word-index') !== g.word_index || !word || word.textContent !== g.word) verdict.missing_rows.push(i);
    });
    var done = false;
    function finish() {
      var v = verdict.video;
      var videoOk = !data.video ? v.present === false
                                : v.present && !v.error && v.finite && v.duration > 0 && (rows.length === 0 || (verdict.seek && verdict.seek.ok));
      verdict.ok = verdict.errors.length === 0 && verdict.rows === verdict.expected_rows && verdict.missing_rows.length === 0 && !!videoOk;
      var out = document.getElementById('selftest');
      out.textContent = JSON.stringify(verdict);
      out.hidden = false;
      document.title = 'selftest ' + (verdict.ok ? 'pass' : 'fail');
    }
    if (!video) {
      verdict.video = { present: false, notice: !!document.getElementById('no-video') };
      finish();
      return;
    }
    function onMetadata() {
      if (done) return;
      done = true;
      verdict.video = { present: true, duration: video.duration, finite: isFinite(video.duration), width: video.videoWidth,
                        height: video.videoHeight, can_play_h264_aac: video.canPlayType('video/mp4; codecs="avc1.42E01E, mp4a.40.2"'), error: null };
      if (rows.length === 0) { finish(); return; }
      // the seek is checked right after the click (currentTime reports the new position at once), so the verdict
      // is complete before the document's load event, which the video delays until its first frame is there
      var target = data.gestures[0].stroke_ms / 1000;
      rows[0].click();
      var x = +cursor.getAttribute('x1');
      verdict.seek = { row: 0, target_s: target, current_s: video.currentTime, cursor_x: x, expected_cursor_x: +xOf(target).toFixed(1),
                       active_row: rows[0].classList.contains('active') };
      verdict.seek.ok = Math.abs(video.currentTime - target) < 0.05 && Math.abs(x - xOf(target)) < 1.0;
      finish();
    }
    video.addEventListener('loadedmetadata', onMetadata);
    video.addEventListener('error', function () {
      if (done) return;
      done = true;
      var e = video.error;
      verdict.video = { present: true, error: e ? 'MediaError ' + e.code + ': ' + e.message : 'error event without MediaError',
                        can_play_h264_aac: video.canPlayType('video/mp4; codecs="avc1.42E01E, mp4a.40.2"') };
      finish();
    });
    if (video.readyState >= 1) onMetadata();
    setTimeout(function () {
      if (done) return;
      done = true;
      verdict.video = { present: true, error: 'no loadedmetadata within 20 s', ready_state: video.readyState, network_state: video.networkState };
      finish();
    }, 20000);
  }
})();
)JS";

// " (authored for joy/high)" for a gesture whose clip the mapping remapped to this emotion or bin, else "".
std::string AuthoredFor(const ReviewGesture& g) {
  if (!g.authored_for) return "";
  return " (authored for " + EscapeHtml(g.authored_for->emotion) + "/" + EscapeHtml(g.authored_for->bin) + ")";
}

void AppendSvg(std::string& h, const ReviewData& data, const TimelineLayout& l) {
  auto x = [&](double ms) { return Num(l.XOf(ms)); };
  h += "<svg id=\"timeline-svg\" viewBox=\"0 " + std::to_string(l.labels_top - 4) + " " + std::to_string(l.width) +
       " " + std::to_string(l.axis_top + 26 - (l.labels_top - 4)) +
       "\" role=\"img\" aria-label=\"word and gesture timeline\">\n";
  const int name_y_words = l.words_top + l.words_height / 2 + 4;
  h += "<text class=\"track-name\" x=\"8\" y=\"" + std::to_string(name_y_words) + "\">words</text>\n";
  h += "<text class=\"track-name\" x=\"8\" y=\"" + std::to_string(l.gestures_top + l.bar_inset + l.bar_height / 2 + 4) +
       "\">gestures</text>\n";

  const std::vector<bool> has_gesture = WordsWithGesture(data);
  for (size_t i = 0; i < data.words.size(); ++i) {
    const ReviewWord& w = data.words[i];
    const double x0 = l.XOf(w.start_ms);
    const double width = std::max(2.0, l.XOf(w.end_ms) - x0);
    const double next = i + 2 < data.words.size() ? l.XOf(data.words[i + 2].start_ms) : l.width;
    const int label_y = l.labels_top + static_cast<int>(i % 2) * l.label_row;
    h += "<g class=\"word" + std::string(has_gesture[i] ? " gesture-word" : "") + "\" data-index=\"" +
         std::to_string(w.index) + "\"><title>" + EscapeHtml(w.text) + ": " + FormatMs(w.start_ms) + "-" +
         FormatMs(w.end_ms) + " ms</title>";
    h += "<line class=\"word-tie\" x1=\"" + Num(x0) + "\" x2=\"" + Num(x0) + "\" y1=\"" + std::to_string(label_y) +
         "\" y2=\"" + std::to_string(l.words_top) + "\"/>";
    h += "<rect x=\"" + Num(x0) + "\" y=\"" + std::to_string(l.words_top) + "\" width=\"" + Num(width) +
         "\" height=\"" + std::to_string(l.words_height) + "\"/>";
    h += "<text x=\"" + Num(x0 + 3) + "\" y=\"" + std::to_string(label_y + 9) + "\">" +
         EscapeHtml(CutLabel(w.text, next - x0 - 6)) + "</text></g>\n";
  }
  for (const ReviewDropped& d : data.dropped) {
    const double cx = l.XOf(d.word_onset_ms);
    const int cy = l.words_top + l.words_height + 5;
    h += "<g class=\"dropped\"><title>dropped: " + EscapeHtml(d.word) + " (" + EscapeHtml(d.clip) +
         "): " + EscapeHtml(d.reason) + "</title><path d=\"M" + Num(cx - 3) + " " + std::to_string(cy - 3) +
         "l6 6m0 -6l-6 6\"/></g>\n";
  }

  for (size_t i = 0; i < data.gestures.size(); ++i) {
    const ReviewGesture& g = data.gestures[i];
    const int lane_top = l.LaneTop(g.lane);
    const int bar_top = lane_top + l.bar_inset;
    const int bar_bottom = bar_top + l.bar_height;
    const std::string band = g.band.empty() ? "none" : g.band;
    const double x0 = l.XOf(g.start_ms);
    const double width = std::max(2.0, l.XOf(g.end_ms) - x0);
    const double w0 = l.XOf(g.word_onset_ms + data.bands.tight_min_ms);
    const double w1 = l.XOf(g.word_onset_ms + data.bands.tight_max_ms);
    h += "<g class=\"gesture band-" + EscapeHtml(band) + "\" data-index=\"" + std::to_string(i) + "\"><title>" +
         EscapeHtml(g.clip) + AuthoredFor(g) + " on '" + EscapeHtml(g.word) + "': onset " + FormatMs(g.word_onset_ms) +
         ", planned " + FormatMs(g.planned_stroke_ms) + ", sim " + FormatMs(g.sim_stroke_ms) + ", frame " +
         FormatMs(g.frame_stroke_ms) + ", delta " + FormatMs(g.delta_ms) + " ms (" + EscapeHtml(band) + ")</title>";
    h += "<rect class=\"tight-window\" x=\"" + Num(w0) + "\" y=\"" + std::to_string(lane_top + 2) + "\" width=\"" +
         Num(std::max(1.0, w1 - w0)) + "\" height=\"" + std::to_string(l.lane_height - 4) + "\"/>";
    h += "<rect class=\"bar\" x=\"" + Num(x0) + "\" y=\"" + std::to_string(bar_top) + "\" width=\"" + Num(width) +
         "\" height=\"" + std::to_string(l.bar_height) + "\"/>";
    h += "<text x=\"" + Num(x0 + 4) + "\" y=\"" + std::to_string(bar_bottom - 3) + "\">" +
         EscapeHtml(CutLabel(g.clip, width - 8)) + "</text>";
    h += "<line class=\"onset\" x1=\"" + x(g.word_onset_ms) + "\" x2=\"" + x(g.word_onset_ms) + "\" y1=\"" +
         std::to_string(l.words_top + l.words_height) + "\" y2=\"" + std::to_string(lane_top + l.lane_height) + "\"/>";
    const std::string xp = x(g.planned_stroke_ms);
    h += "<line class=\"planned\" x1=\"" + xp + "\" x2=\"" + xp + "\" y1=\"" + std::to_string(bar_top - 2) +
         "\" y2=\"" + std::to_string(bar_bottom + 2) + "\"/>";
    h += "<path class=\"planned-mark\" d=\"M" + Num(l.XOf(g.planned_stroke_ms) - 4) + " " +
         std::to_string(bar_top - 6) + "h8l-4 5z\"/>";
    if (g.sim_stroke_ms) {
      const std::string xs = x(*g.sim_stroke_ms);
      h += "<line class=\"sim\" x1=\"" + xs + "\" x2=\"" + xs + "\" y1=\"" + std::to_string(bar_top) + "\" y2=\"" +
           std::to_string(bar_bottom) + "\"/>";
      h += "<rect class=\"sim-mark\" x=\"" + Num(l.XOf(*g.sim_stroke_ms) - 3) + "\" y=\"" + std::to_string(bar_bottom) +
           "\" width=\"6\" height=\"4\"/>";
    }
    if (g.frame_stroke_ms) {
      const double xf = l.XOf(*g.frame_stroke_ms);
      h += "<line class=\"frame\" x1=\"" + Num(xf) + "\" x2=\"" + Num(xf) + "\" y1=\"" + std::to_string(bar_top + 3) +
           "\" y2=\"" + std::to_string(bar_bottom - 3) + "\"/>";
      h += "<path class=\"frame-mark\" d=\"M" + Num(xf) + " " + std::to_string(bar_bottom) +
           "l3.5 3.5l-3.5 3.5l-3.5 -3.5z\"/>";
    }
    h += "</g>\n";
  }
  h += BeatLaneSvg(data, l);

  h += "<line class=\"axis\" x1=\"" + std::to_string(l.plot_left) + "\" x2=\"" + std::to_string(l.plot_right) +
       "\" y1=\"" + std::to_string(l.axis_top) + "\" y2=\"" + std::to_string(l.axis_top) + "\"/>\n";
  const double step = TickStepMs(l.duration_ms, l.plot_right - l.plot_left);
  for (int k = 0;; ++k) {
    const double t = k * step / 5.0;
    if (t > l.duration_ms + 1e-6) break;
    const bool major = k % 5 == 0;
    h += "<line class=\"axis\" x1=\"" + x(t) + "\" x2=\"" + x(t) + "\" y1=\"" + std::to_string(l.axis_top) +
         "\" y2=\"" + std::to_string(l.axis_top + (major ? 6 : 3)) + "\"/>";
    if (major) {
      h += "<text text-anchor=\"middle\" x=\"" + x(t) + "\" y=\"" + std::to_string(l.axis_top + 18) + "\">" +
           FormatAxisSeconds(t, step) + "</text>";
    }
    h += "\n";
  }
  h += "<line id=\"cursor\" x1=\"" + std::to_string(l.plot_left) + "\" x2=\"" + std::to_string(l.plot_left) +
       "\" y1=\"" + std::to_string(l.labels_top - 4) + "\" y2=\"" + std::to_string(l.axis_top) + "\"/>\n";
  h += "</svg>\n";
}

void Row(std::string& h, const std::string& term, const std::string& escaped_value) {
  h += "<dt>" + EscapeHtml(term) + "</dt><dd>" + escaped_value + "</dd>\n";
}

// The delivered video read back (docs/timing-checks.md, "Delivered video"): one row per criterion, its failures.
void AppendVideoCheck(std::string& h, const report::VideoCheck& v) {
  auto row = [&h](const char* what, const std::string& measured, const std::string& limit, bool ok) {
    h += std::string("<tr class=\"") + (ok ? "band-tight" : "band-miss") + "\"><td class=\"text\">" + what +
         "</td><td>" + measured + "</td><td>" + limit + "</td><td class=\"text band\"><span>" + (ok ? "pass" : "fail") +
         "</span></td></tr>\n";
  };
  auto within = [](const std::optional<double>& ms, double limit) { return !ms || std::fabs(*ms) <= limit; };
  h += std::string("<section id=\"video-check\">\n<h2>Delivered video: ") + (v.pass ? "PASS" : "FAIL") +
       "</h2>\n<table>\n<thead><tr><th class=\"text\">check</th><th>measured</th><th>limit</th>"
       "<th class=\"text\">result</th></tr></thead>\n<tbody>\n";
  row("audio/video start offset", v.av_offset_ms ? Num(*v.av_offset_ms, 2) + " ms" : "- (no audio)",
      "&plusmn;" + Num(v.limits.av_offset_ms, 1) + " ms", within(v.av_offset_ms, v.limits.av_offset_ms));
  row("audio lag against speech.wav",
      v.audio_lag_ms ? Num(*v.audio_lag_ms, 2) + " ms (correlation " + Num(v.audio_correlation.value_or(0.0), 3) + ")"
                     : "- (silent)",
      "&plusmn;" + Num(v.limits.audio_lag_ms, 1) + " ms", within(v.audio_lag_ms, v.limits.audio_lag_ms));
  row("frames decoded", std::to_string(v.frames), std::to_string(v.expected_frames) + " rendered",
      v.frames == v.expected_frames);
  row("stroke frames (worst mean abs difference)",
      std::to_string(v.stroke_frames) + " compared, " + Num(v.max_stroke_frame_diff, 2),
      Num(v.limits.stroke_frame_diff, 2), v.stroke_frames_match);
  row("speech.wav onsets found in the video's audio",
      std::to_string(v.matched_onsets) + " of " + std::to_string(v.speech_onsets),
      Num(100.0 * v.limits.onset_match, 0) + "% within " + Num(v.limits.onset_tolerance_ms, 1) + " ms",
      v.audio_onsets_match);
  h += "</tbody>\n</table>\n";
  if (!v.failures.empty()) {
    h += "<ul>\n";
    for (const std::string& failure : v.failures) h += "<li>" + EscapeHtml(failure) + "</li>\n";
    h += "</ul>\n";
  }
  h += "</section>\n";
}

}  // namespace

std::string EscapeHtml(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string ReviewHtml(const ReviewData& data, const HtmlParams& params) {
  const TimelineLayout l = LayoutTimeline(data, {.width = params.timeline_width});
  const report::TimingSummary& s = data.summary;
  const std::string predictor = data.predictor.empty() ? "unknown" : data.predictor;
  const std::string mapping = data.mapping.empty() ? "unknown" : data.mapping;

  std::string h;
  h.reserve(64 * 1024);
  h += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  h += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  h += "<title>Gesture review: " + EscapeHtml(CutLabel(data.text, 80 * 6.6)) + "</title>\n";
  h += "<script>" + std::string(kErrorHook) + "</script>\n";
  h += "<style>" + std::string(kStyle) + BeatLaneCss(data) + "</style>\n</head>\n<body>\n";

  h += "<header>\n<h1>Gesture review</h1>\n<p class=\"utterance\">&ldquo;" + EscapeHtml(data.text) + "&rdquo;</p>\n";
  h += "<div class=\"badges\"><span>emotion: " + EscapeHtml(data.emotion) +
       "</span><span>predictor: " + EscapeHtml(predictor) + "</span><span>mapping: " + EscapeHtml(mapping) +
       "</span><span class=\"" + (s.pass ? "pass" : "fail") + "\">" + EscapeHtml(SummaryText(s)) +
       "</span></div>\n</header>\n<main>\n";

  h += "<section id=\"player\">\n";
  if (!data.video.empty()) {
    h += "<video id=\"video\" src=\"" + EscapeHtml(data.video) + "\" controls preload=\"auto\" playsinline></video>\n";
  } else {
    h +=
        "<div id=\"no-video\" class=\"no-video\">This render has no video (it was rendered with <code>--no-video</code>"
        "): the timeline and the table show the plan and the strokes measured in the simulation.</div>\n";
  }
  h += "<div id=\"clock\">0.000 s</div>\n</section>\n";

  h += "<section id=\"timeline\">\n<h2>Timeline</h2>\n";
  AppendSvg(h, data, l);
  h +=
      "<div class=\"legend\"><span><i class=\"l-tight\"></i>tight</span><span><i class=\"l-lenient\"></i>lenient</span>"
      "<span><i class=\"l-miss\"></i>miss</span><span><i class=\"l-window\"></i>tight window (" +
      FormatMs(data.bands.tight_min_ms) + " to " + FormatMs(data.bands.tight_max_ms) +
      " ms from onset)</span><span><i class=\"l-planned\"></i>planned stroke</span>"
      "<span><i class=\"l-sim\"></i>sim stroke</span><span><i class=\"l-frame\"></i>frame stroke</span>";
  if (data.HasBeatLane()) h += "<span><i class=\"l-beat\"></i>beat (up: + amplitude, down: &minus;)</span>";
  h += "<span><i class=\"l-cursor\"></i>playback</span><span>dashed: word onset, &times;: dropped</span></div>\n";
  h += "<p class=\"hint\">Click the timeline to seek; click a gesture bar or a table row to jump to its stroke.</p>\n";
  h += "</section>\n";

  h += "<section id=\"offsets\">\n<h2>Offsets (ms from the start of the audio)</h2>\n<table>\n<thead><tr>"
       "<th class=\"text\">word</th><th>onset</th><th>planned</th><th>sim stroke</th><th>frame stroke</th>"
       "<th>delta</th><th class=\"text\">band</th><th class=\"text\">clip</th></tr></thead>\n<tbody>\n";
  for (size_t i = 0; i < data.gestures.size(); ++i) {
    const ReviewGesture& g = data.gestures[i];
    const std::string band = g.band.empty() ? "none" : g.band;
    std::string clip = EscapeHtml(g.clip);
    if (!g.bin.empty()) clip += " <small>(" + EscapeHtml(g.bin) + ", " + Num(g.intensity, 2) + ")</small>";
    if (g.authored_for) clip += " <small class=\"remapped\">remapped:" + AuthoredFor(g) + "</small>";
    h += "<tr class=\"gesture band-" + EscapeHtml(band) + "\" id=\"g" + std::to_string(i) + "\" data-word-index=\"" +
         std::to_string(g.word_index) + "\" data-stroke-ms=\"" + Num(g.ReviewStrokeMs()) + "\" tabindex=\"0\">";
    h += "<td class=\"text word\">" + EscapeHtml(g.word) + "</td><td>" + FormatMs(g.word_onset_ms) + "</td><td>" +
         FormatMs(g.planned_stroke_ms) + "</td><td>" + FormatMs(g.sim_stroke_ms) + "</td><td>" +
         FormatMs(g.frame_stroke_ms) + "</td><td>" + FormatMs(g.delta_ms) + "</td><td class=\"text band\"><span>" +
         EscapeHtml(g.band.empty() ? "not measured" : g.band) + "</span></td><td class=\"text\">" + clip +
         "</td></tr>\n";
  }
  h += "</tbody>\n</table>\n";
  if (data.gestures.empty()) h += "<p class=\"hint\">No gesture was scheduled for this utterance.</p>\n";
  h += "<p class=\"hint\">delta = sim stroke &minus; word onset; a row click seeks the video to the " +
       std::string(data.video.empty() ? "stroke" : "frame stroke (the sim stroke where no frames were measured)") +
       ".</p>\n</section>\n";

  h += "<section id=\"summary\">\n<h2>Summary</h2>\n<dl>\n";
  Row(h, "emotion", EscapeHtml(data.emotion));
  Row(h, "predictor", EscapeHtml(predictor));
  Row(h, "mapping", EscapeHtml(mapping));
  if (!data.speech_source.empty()) Row(h, "speech", EscapeHtml(data.speech_source));
  Row(h, "duration", FormatMs(data.duration_ms) + " ms");
  Row(h, "bands",
      "tight " + FormatMs(data.bands.tight_min_ms) + " to " + FormatMs(data.bands.tight_max_ms) +
          " ms, lenient |delta| &le; " + FormatMs(data.bands.lenient_abs_ms) + " ms");
  Row(h, "result", EscapeHtml(SummaryText(s)));
  Row(h, "mean delta", FormatMs(s.mean_delta_ms) + " ms");
  Row(h, "max |delta|", FormatMs(s.max_abs_delta_ms) + " ms");
  Row(h, "mean sim lag", FormatMs(s.mean_sim_lag_ms) + " ms (sim stroke &minus; planned)");
  Row(h, "max sim/frame disagreement",
      s.max_sim_frame_disagreement_ms ? FormatMs(s.max_sim_frame_disagreement_ms) + " ms" : "- (no frames measured)");
  if (s.frame_period_ms > 0) Row(h, "frame period", FormatMs(s.frame_period_ms) + " ms");
  for (const auto& [term, value] : BeatSummaryRows(data)) Row(h, term, value);
  h += "</dl>\n</section>\n";
  if (data.video_check) AppendVideoCheck(h, *data.video_check);

  h += "<section id=\"dropped\">\n<h2>Dropped gestures (" + std::to_string(data.dropped.size()) + ")</h2>\n";
  if (data.dropped.empty()) {
    h += "<p class=\"hint\">None: every planned gesture was kept.</p>\n";
  } else {
    h += "<ul>\n";
    for (const ReviewDropped& d : data.dropped) {
      h += "<li><b>" + EscapeHtml(d.word) + "</b> (word " + std::to_string(d.word_index) + ", onset " +
           FormatMs(d.word_onset_ms) + " ms" + (d.clip.empty() ? "" : ", " + EscapeHtml(d.clip)) +
           "): " + EscapeHtml(d.reason) +
           (d.reason_id.empty() ? "" : " <span class=\"reason-id\">[" + EscapeHtml(d.reason_id) + "]</span>") +
           "</li>\n";
    }
    h += "</ul>\n";
  }
  h += "</section>\n<pre id=\"selftest\" hidden></pre>\n</main>\n";

  nlohmann::json js;
  js["selftest_format"] = kSelftestFormat;
  js["duration_ms"] = data.duration_ms;
  js["plot_left"] = l.plot_left;
  js["plot_right"] = l.plot_right;
  js["video"] = data.video.empty() ? nlohmann::json(nullptr) : nlohmann::json(data.video);
  js["gestures"] = nlohmann::json::array();
  for (const ReviewGesture& g : data.gestures) {
    js["gestures"].push_back({{"word", g.word},
                              {"word_index", g.word_index},
                              {"clip", g.clip},
                              {"start_ms", g.start_ms},
                              {"end_ms", g.end_ms},
                              {"stroke_ms", g.ReviewStrokeMs()}});
  }
  js["words"] = nlohmann::json::array();
  for (const ReviewWord& w : data.words) js["words"].push_back({{"start_ms", w.start_ms}, {"end_ms", w.end_ms}});
  h += "<script type=\"application/json\" id=\"review-data\">" + ScriptJson(js) + "</script>\n";
  h += "<script>" + std::string(kScript) + "</script>\n</body>\n</html>\n";
  return h;
}

}  // namespace gesture::review
