// A timing.json document as `gesture render` writes it, built in code so each test can edit one field.
#pragma once

#include <nlohmann/json.hpp>

#include <cmath>
#include <string>

namespace gesture::report::fixture {

inline nlohmann::json Gesture(const std::string& word, int index, const std::string& clip, double onset_ms,
                              double stroke_ms) {
  const double delta = stroke_ms - onset_ms;
  const char* band = (delta >= -160.0 && delta <= 0.0) ? "tight" : (std::abs(delta) <= 500.0 ? "lenient" : "miss");
  return {{"word", word},
          {"word_index", index},
          {"word_onset_ms", onset_ms},
          {"clip", clip},
          {"stroke_joint", "neck_pitch"},
          {"start_ms", stroke_ms - 470.0},
          {"planned_stroke_ms", stroke_ms},
          {"sim_stroke_ms", stroke_ms},
          {"delta_ms", delta},
          {"band", band},
          {"frame_stroke_ms", stroke_ms + 5.0},
          {"frame_delta_ms", delta + 5.0}};
}

// Three gestures: tight, lenient (-300 ms) and tight.
inline nlohmann::json ThreeGestures() {
  nlohmann::json doc;
  doc["gestures"] = {Gesture("huge", 1, "joy_high", 500.0, 420.0), Gesture("wave", 2, "joy_mid", 1000.0, 700.0),
                     Gesture("boat", 6, "joy_low", 2000.0, 1920.0)};
  doc["summary"] = {{"bands", {{"lenient_abs_ms", 500.0}, {"tight_ms", {-160.0, 0.0}}}},
                    {"frame_period_ms", 33.3},
                    {"gestures", 3},
                    {"lenient", 1},
                    {"max_abs_delta_ms", 300.0},
                    {"max_sim_frame_disagreement_ms", 5.0},
                    {"mean_delta_ms", -153.3},
                    {"mean_sim_lag_ms", 0.0},
                    {"miss", 0},
                    {"pass", true},
                    {"tight", 2}};
  return doc;
}

// timing.json's "video" section of a render whose delivered video passed its check, or (pass = false) whose audio
// is 40 ms late.
inline nlohmann::json VideoSection(bool pass = true) {
  nlohmann::json v = {{"pass", pass},
                      {"av_offset_ms", 0.0},
                      {"audio_lag_ms", pass ? 0.02 : 40.0},
                      {"audio_correlation", 0.998},
                      {"frames", 178},
                      {"expected_frames", 178},
                      {"stroke_frames_match", true},
                      {"stroke_frames", 3},
                      {"max_stroke_frame_diff", 0.51},
                      {"audio_onsets_match", pass},
                      {"speech_onsets", 35},
                      {"matched_onsets", pass ? 32 : 6},
                      {"limits",
                       {{"av_offset_ms", 1.0},
                        {"audio_lag_ms", 1.0},
                        {"stroke_frame_diff", 3.0},
                        {"onset_tolerance_ms", 23.22},
                        {"onset_match", 0.8}}},
                      {"failures", nlohmann::json::array()}};
  if (!pass) {
    v["failures"] = {
        "audio lag +40.0 ms against speech.wav (cross-correlation, relative to the first frame; limit 1.0 ms)",
        "only 6 of 35 speech.wav onsets have an onset in the video's audio within 23.2 ms (limit 80%)"};
  }
  return v;
}

}  // namespace gesture::report::fixture
