#include "schedule/export.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "core/emotion.h"
#include "core/format.h"
#include "core/paths.h"

namespace gesture::schedule {

using nlohmann::ordered_json;

namespace {

// Times are written in ms rounded to 1 us, so goldens do not depend on the last bits of a double.
double Ms(double v) { return std::round(v * 1000.0) / 1000.0; }
// Joint values to 1 urad (1 um for a slide).
double Micro(double v) { return std::round(v * 1e6) / 1e6; }

// "s1:w3-0.080" / "s1:w3+0.120": a BML sync-point reference to word mark w<index> with an offset in seconds.
std::string SyncRef(int word_index, double offset_ms) {
  const double s = std::round(offset_ms) / 1000.0;
  std::string out = "s1:w" + std::to_string(word_index);
  if (std::abs(s) < 0.0005) return out;
  return out + (s < 0 ? "-" : "+") + FormatFixed(std::abs(s), 3);
}

std::string XmlEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string VttEscape(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&') out += "&amp;";
    else if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else out += c;
  }
  return out;
}

}  // namespace

nlohmann::ordered_json TimelineToJson(const Timeline& tl) {
  ordered_json doc;
  doc["format"] = "gesture-timeline/1";
  doc["emotion"] = std::string(EmotionName(tl.emotion()));
  doc["library"] = DataRelativePath(tl.library_source());
  doc["idle_clip"] = tl.idle_clip();
  doc["lead_ms"] = Ms(tl.params().lead_ms);
  doc["blend_ms"] = Ms(tl.params().blend_ms);
  doc["audio_end_ms"] = Ms(tl.audio_end_ms());
  std::map<int, const ScheduledGesture*> by_word;
  for (const auto& g : tl.gestures()) by_word[g.word_index] = &g;
  ordered_json words = ordered_json::array();
  for (size_t i = 0; i < tl.words().size(); ++i) {
    const WordTiming& w = tl.words()[i];
    auto it = by_word.find(static_cast<int>(i));
    words.push_back({{"index", i},
                     {"text", w.text},
                     {"start_ms", Ms(w.start_ms)},
                     {"end_ms", Ms(w.end_ms)},
                     {"gesture", it == by_word.end() ? ordered_json(nullptr) : ordered_json(it->second->clip)}});
  }
  doc["words"] = words;
  ordered_json gestures = ordered_json::array();
  for (const auto& g : tl.gestures()) {
    const auto& s = g.clip_ptr->sync();
    gestures.push_back({{"word", g.word},
                        {"word_index", g.word_index},
                        {"word_onset_ms", Ms(g.word_onset_ms)},
                        {"clip", g.clip},
                        {"bin", g.bin},
                        {"intensity", g.intensity},
                        {"amplitude", g.amplitude},
                        {"start_ms", Ms(g.start_ms)},
                        {"planned_stroke_ms", Ms(g.planned_stroke_ms)},
                        {"end_ms", Ms(g.end_ms)},
                        {"fade_start_ms", Ms(g.fade_start_ms)},
                        {"entry_ms", Ms(g.entry_ms)},
                        {"full_weight_ms", Ms(g.full_weight_ms)},
                        {"coarticulated_from", g.coarticulated_from},
                        {"lead_ms", Ms(g.planned_stroke_ms - g.word_onset_ms)},
                        {"stroke_lag_ms", Ms(g.stroke_lag_ms)},
                        {"adjustment", g.adjustment},
                        {"sync_ms",
                         {{"start", Ms(g.SyncMs(s.start))},
                          {"ready", Ms(g.SyncMs(s.ready))},
                          {"stroke", Ms(g.SyncMs(s.stroke))},
                          {"relax", Ms(g.SyncMs(s.relax))},
                          {"end", Ms(g.SyncMs(s.end))}}}});
    // Only for a remapped clip, so that every other gesture entry reads as before.
    if (g.remap)
      gestures.back()["authored_for"] = {{"emotion", g.remap->authored_emotion}, {"bin", g.remap->authored_bin}};
  }
  doc["gestures"] = gestures;
  ordered_json dropped = ordered_json::array();
  for (const auto& d : tl.dropped())
    dropped.push_back({{"word", d.word},
                       {"word_index", d.word_index},
                       {"word_onset_ms", Ms(d.word_onset_ms)},
                       {"intensity", d.intensity},
                       {"clip", d.clip},
                       {"reason_id", d.reason_id},
                       {"reason", d.reason}});
  doc["dropped"] = dropped;
  // The beat layer (docs/timeline-format.md "beats"): each beat's joint values at its key; null when it is off.
  const BeatLayer& layer = tl.beat_layer();
  ordered_json beats = ordered_json::array();
  for (const ScheduledBeat& b : layer.beats()) {
    ordered_json joints = ordered_json::object();
    for (size_t k = 0; k < layer.joints().size(); ++k)
      joints[layer.joint_names()[k]] = Micro(b.weight * layer.amplitudes()[k]);
    beats.push_back({{"time_ms", Ms(b.time_ms)},
                     {"commanded_ms", Ms(b.commanded_ms)},
                     {"amplitude", Micro(layer.PrimaryValue(b))},
                     {"joint", layer.primary_joint()},
                     {"joints", std::move(joints)},
                     {"strength", Ms(b.strength)},
                     {"source", b.source},
                     {"word_index", b.word_index}});
  }
  doc["beat_layer"] = layer.joints().empty() ? ordered_json(nullptr)
                                             : ordered_json{{"lag_ms", Ms(layer.lag_ms())},
                                                            {"suppressed", layer.suppressed()},
                                                            {"too_fast", layer.too_fast()}};
  doc["beats"] = std::move(beats);
  return doc;
}

std::string TimelineToJsonText(const Timeline& tl) { return TimelineToJson(tl).dump(2) + "\n"; }

std::string TimelineToBml(const Timeline& tl) {
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  out += "<bml xmlns=\"http://www.bml-initiative.org/bml/bml-1.0\" id=\"bml1\" characterId=\"haru\">\n";
  out += "  <speech id=\"s1\">\n    <text>";
  for (size_t i = 0; i < tl.words().size(); ++i) {
    if (i) out += " ";
    out += "<sync id=\"w" + std::to_string(i) + "\"/>" + XmlEscape(tl.words()[i].text);
  }
  out += "</text>\n  </speech>\n";
  int n = 0;
  for (const auto& g : tl.gestures()) {
    const auto& s = g.clip_ptr->sync();
    // BML states the intended sync points (stroke = onset + lead); compensating actuator lag is the realizer's job.
    auto ref = [&](double clip_time_s) {
      return SyncRef(g.word_index, g.SyncMs(clip_time_s) + g.stroke_lag_ms - g.word_onset_ms);
    };
    out += "  <gesture id=\"g" + std::to_string(++n) + "\" lexeme=\"" + XmlEscape(g.clip) + "\" start=\"" +
           ref(s.start) + "\" ready=\"" + ref(s.ready) + "\" stroke=\"" + ref(s.stroke) + "\" relax=\"" +
           ref(std::min(s.relax, (g.end_ms - g.start_ms) / 1000.0)) + "\" end=\"" +
           SyncRef(g.word_index, g.end_ms - g.word_onset_ms) + "\"/>\n";
  }
  // Beats as BML beat gestures: the stroke is where the motion turns, on the word it falls in (or the last word
  // before a pause); start and end are where the beat's move begins and ends.
  const std::vector<ScheduledBeat>& beats = tl.beat_layer().beats();
  for (size_t i = 0; i < beats.size(); ++i) {
    const ScheduledBeat& b = beats[i];
    int word = b.word_index;
    if (word < 0)  // the last word that starts before the beat
      word = static_cast<int>(std::upper_bound(tl.words().begin(), tl.words().end(), b.time_ms,
                                               [](double t, const WordTiming& w) { return t < w.start_ms; }) -
                              tl.words().begin()) -
             1;
    if (word < 0) continue;  // before the first word: nothing to refer to
    const double onset = tl.words()[static_cast<size_t>(word)].start_ms;
    const double from = i > 0 ? std::max(beats[i - 1].time_ms, b.time_ms - 500.0) : b.time_ms - 300.0;
    const double to = i + 1 < beats.size() ? std::min(beats[i + 1].time_ms, b.time_ms + 500.0) : b.time_ms + 300.0;
    out += "  <gesture id=\"b" + std::to_string(i + 1) + "\" lexeme=\"BEAT\" start=\"" + SyncRef(word, from - onset) +
           "\" stroke=\"" + SyncRef(word, b.time_ms - onset) + "\" end=\"" + SyncRef(word, to - onset) + "\"/>\n";
  }
  out += "</bml>\n";
  return out;
}

std::string VttTimestamp(double ms) {
  long long total = std::llround(std::max(0.0, ms));
  const long long h = total / 3600000, m = total / 60000 % 60, s = total / 1000 % 60, f = total % 1000;
  char buf[32];
  std::snprintf(buf, sizeof buf, "%02lld:%02lld:%02lld.%03lld", h, m, s, f);
  return buf;
}

std::string TimelineToWebVtt(const Timeline& tl) {
  std::map<int, const ScheduledGesture*> by_word;
  for (const auto& g : tl.gestures()) by_word[g.word_index] = &g;
  std::string out = "WEBVTT\n";
  for (size_t i = 0; i < tl.words().size(); ++i) {
    const WordTiming& w = tl.words()[i];
    out += "\nw" + std::to_string(i) + "\n" + VttTimestamp(w.start_ms) + " --> " +
           VttTimestamp(std::max(w.end_ms, w.start_ms + 1.0)) + "\n" + VttEscape(w.text);
    if (auto it = by_word.find(static_cast<int>(i)); it != by_word.end()) {
      out += " [" + it->second->clip + ", intensity " + FormatFixed(it->second->intensity, 2) + "]";
    }
    out += "\n";
  }
  return out;
}

}  // namespace gesture::schedule
