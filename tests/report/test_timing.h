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

}  // namespace gesture::report::fixture
