// A small render's JSON files (3 words with gestures, one dropped, the second gesture overlapping the first),
// for the review tests. Times in ms.
#pragma once

#include <nlohmann/json.hpp>

#include "review/review_data.h"

namespace gesture::review::testing {

inline RenderJson SmallRender() {
  using nlohmann::json;
  RenderJson in;
  in.words =
      json::parse(R"({"format": "gesture.timings", "version": 1, "text": "We climbed a <huge> & \"tall\" mountain",
    "duration_ms": 3000.0, "source": "espeak-ng voice=en-us",
    "words": [{"word": "We", "start_ms": 0.0, "end_ms": 200.0}, {"word": "climbed", "start_ms": 200.0, "end_ms": 700.0},
              {"word": "a", "start_ms": 700.0, "end_ms": 800.0}, {"word": "<huge>", "start_ms": 800.0, "end_ms": 1300.0},
              {"word": "tall", "start_ms": 1400.0, "end_ms": 1900.0}, {"word": "mountain", "start_ms": 2000.0, "end_ms": 2700.0}]})");
  in.timeline =
      json::parse(R"({"format": "gesture-timeline/1", "emotion": "joy", "library": "/x/animations/library.json",
    "lead_ms": -80.0, "audio_end_ms": 3000.0,
    "words": [{"index": 0, "text": "We", "start_ms": 0.0, "end_ms": 200.0, "gesture": null},
              {"index": 1, "text": "climbed", "start_ms": 200.0, "end_ms": 700.0, "gesture": "joy_mid"},
              {"index": 2, "text": "a", "start_ms": 700.0, "end_ms": 800.0, "gesture": null},
              {"index": 3, "text": "<huge>", "start_ms": 800.0, "end_ms": 1300.0, "gesture": "joy_high"},
              {"index": 4, "text": "tall", "start_ms": 1400.0, "end_ms": 1900.0, "gesture": null},
              {"index": 5, "text": "mountain", "start_ms": 2000.0, "end_ms": 2700.0, "gesture": "joy_low"}],
    "gestures": [
      {"word": "climbed", "word_index": 1, "word_onset_ms": 200.0, "clip": "joy_mid", "bin": "mid", "intensity": 0.55,
       "start_ms": 0.0, "planned_stroke_ms": 120.0, "end_ms": 900.0, "adjustment": "shifted_to_start"},
      {"word": "<huge>", "word_index": 3, "word_onset_ms": 800.0, "clip": "joy_high", "bin": "high", "intensity": 0.9,
       "start_ms": 500.0, "planned_stroke_ms": 720.0, "end_ms": 1500.0, "adjustment": ""},
      {"word": "mountain", "word_index": 5, "word_onset_ms": 2000.0, "clip": "joy_low", "bin": "low", "intensity": 0.2,
       "start_ms": 1600.0, "planned_stroke_ms": 1920.0, "end_ms": 2900.0, "adjustment": ""}],
    "dropped": [{"word": "tall", "word_index": 4, "word_onset_ms": 1400.0, "intensity": 0.4, "clip": "joy_mid",
                 "reason_id": "overlap_weaker", "reason": "'<huge>' (intensity 90%) is still playing"}]})");
  in.timing = json::parse(R"({"gestures": [
      {"band": "tight", "clip": "joy_mid", "delta_ms": -60.0, "frame_delta_ms": -55.0, "frame_stroke_ms": 145.0,
       "planned_stroke_ms": 120.0, "sim_stroke_ms": 140.0, "stroke_joint": "neck_pitch", "start_ms": 0.0, "word": "climbed", "word_index": 1, "word_onset_ms": 200.0},
      {"band": "lenient", "clip": "joy_high", "delta_ms": 150.0, "frame_delta_ms": 160.0, "frame_stroke_ms": 960.0,
       "planned_stroke_ms": 720.0, "sim_stroke_ms": 950.0, "stroke_joint": "neck_pitch", "start_ms": 500.0, "word": "<huge>", "word_index": 3, "word_onset_ms": 800.0},
      {"band": "miss", "clip": "joy_low", "delta_ms": 620.0, "frame_delta_ms": null, "frame_stroke_ms": null,
       "planned_stroke_ms": 1920.0, "sim_stroke_ms": 2620.0, "stroke_joint": "neck_pitch", "start_ms": 1600.0, "word": "mountain", "word_index": 5, "word_onset_ms": 2000.0}],
    "summary": {"bands": {"lenient_abs_ms": 500.0, "tight_ms": [-160.0, 0.0]}, "frame_period_ms": 33.3, "gestures": 3,
                "lenient": 1, "max_abs_delta_ms": 620.0, "max_sim_frame_disagreement_ms": 10.0, "mean_delta_ms": 236.7,
                "mean_sim_lag_ms": 316.7, "miss": 1, "pass": false, "tight": 1}})");
  in.prediction =
      json::parse(R"({"model": "lexical-baseline", "meaningful": true, "emotion": "joy", "text": "x", "words": []})");
  return in;
}

// The same render with a beat layer: a beat on "a" (the largest amplitude), one in the pause before "tall"
// (negative), a small one on "mountain"; and timing.json's beat count, rate and synchrony scores with their chance
// levels.
inline RenderJson SmallRenderWithBeats() {
  using nlohmann::json;
  RenderJson in = SmallRender();
  in.timeline["beat_layer"] = json::parse(R"({"lag_ms": 83.0, "suppressed": 2})");
  in.timeline["beats"] = json::parse(R"([
    {"time_ms": 750.0, "commanded_ms": 667.0, "amplitude": 0.06, "joint": "neck_pitch",
     "joints": {"neck_pitch": 0.06, "neck_roll": 0.03}, "strength": 0.9, "source": "stress", "word_index": 2},
    {"time_ms": 1350.0, "commanded_ms": 1267.0, "amplitude": -0.03, "joint": "neck_pitch",
     "joints": {"neck_pitch": -0.03, "neck_roll": -0.015}, "strength": 0.5, "source": "onset", "word_index": -1},
    {"time_ms": 2400.0, "commanded_ms": 2317.0, "amplitude": 0.012, "joint": "neck_pitch",
     "joints": {"neck_pitch": 0.012, "neck_roll": 0.006}, "strength": 0.25, "source": "word", "word_index": 5}])");
  nlohmann::json& s = in.timing["summary"];
  s["beat_consistency"] = 0.61;
  s["beat_consistency_control"] = 0.548;
  s["beat_align"] = 0.652;
  s["beat_align_control"] = 0.543;
  s["sync_counts"] = json::parse(R"({"audio_onsets": 12, "bc_motion_beats": 9, "beat_align_motion_beats": 5,
                                     "joints": 2})");
  s["beats"] = 3;
  s["beats_per_second"] = 1.0;
  return in;
}

// The same render with no gesture scheduled (timing.json's summary then counts none).
inline RenderJson SmallRenderWithoutGestures() {
  RenderJson in = SmallRender();
  in.timeline["gestures"] = nlohmann::json::array();
  in.timing["gestures"] = nlohmann::json::array();
  nlohmann::json& s = in.timing["summary"];
  for (const char* count : {"gestures", "tight", "lenient", "miss"}) s[count] = 0;
  for (const char* ms : {"max_abs_delta_ms", "mean_delta_ms", "mean_sim_lag_ms"}) s[ms] = 0.0;
  s["max_sim_frame_disagreement_ms"] = nullptr;
  s["pass"] = true;
  return in;
}

}  // namespace gesture::review::testing
