// Shared by the schedule tests: the shipped animation library validated against the fixture robot, and helpers
// that make word timings and predictions.
#pragma once

#include <string>
#include <vector>

#include "animation/library.h"
#include "core/types.h"

namespace gesture::schedule::testing {

inline const animation::Library& ShippedLibrary() {
  static const animation::Library library =
      animation::LoadLibrary(std::string(GESTURE_SOURCE_ROOT) + "/animations/library.json",
                             animation::LoadRobotLimits(std::string(GESTURE_TEST_DATA) + "/animation/robot.urdf"));
  return library;
}

struct W {
  std::string text;
  double start_ms, end_ms;
  bool placement = false;
  double intensity = 0.0;
};

inline std::vector<WordTiming> Timings(const std::vector<W>& words) {
  std::vector<WordTiming> out;
  int offset = 0;
  for (const auto& w : words) {
    out.push_back({w.text, offset, offset + static_cast<int>(w.text.size()), w.start_ms, w.end_ms});
    offset += static_cast<int>(w.text.size()) + 1;
  }
  return out;
}

inline std::vector<WordPrediction> Predictions(const std::vector<W>& words) {
  std::vector<WordPrediction> out;
  for (size_t i = 0; i < words.size(); ++i)
    out.push_back(
        {words[i].text, static_cast<int>(i), words[i].placement ? 0.9 : 0.1, words[i].placement, words[i].intensity});
  return out;
}

}  // namespace gesture::schedule::testing
