// The regression suite's manifest (renders/regression/suite.json, format "gesture-regression-suite/1",
// docs/regression.md): render settings shared by every case, the tolerances, and the cases (utterances x
// emotions, synthesized or imported from a TextGrid). Goldens live next to it in <suite>/<case id>/.
//
//   gesture::regress::Suite suite = gesture::regress::LoadSuite("renders/regression");
//   for (const auto& c : suite.cases) std::puts(c.id.c_str());
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "core/emotion.h"
#include "golden/frame_compare.h"
#include "render/renderer.h"

namespace gesture::regress {

inline constexpr const char* kSuiteFormat = "gesture-regression-suite/1";
inline constexpr const char* kManifestName = "suite.json";

struct SuiteRender {
  std::string model = "baseline";  // predictor: "baseline" keeps goldens independent of the trained model
  render::RenderParams params{
      .width = 160, .height = 120, .camera = "three_quarter", .quality = render::Quality::kDraft};
  double fps = 30.0;
  std::string voice = "en-us";
  int rate_wpm = 160;
};

struct SuiteCase {
  std::string id;  // [a-z0-9_-]+, unique; the golden folder's name
  Emotion emotion = Emotion::kNeutral;
  std::string text;          // synthesized with espeak-ng, or checked against the imported timings
  std::string timings_path;  // imported TextGrid / timings JSON, resolved against the suite folder
  std::string audio_path;    // optional recording for the timings, resolved likewise
  std::string model;         // "" the suite's model
  // Optional intensity override: the k-th word the predictor places a gesture on gets intensity[k % n], so a
  // case can exercise chosen intensity bins whatever the predictor's intensities; empty keeps the predictor's.
  std::vector<double> intensity;
  bool beats =
      true;  // the beat layer (pipeline::RenderJob::beats); false renders the gestures over the idle layer only
  std::string notes;
};

struct Suite {
  std::string dir;            // the suite folder
  std::string manifest_path;  // dir/suite.json
  std::string name, notes;
  SuiteRender render;
  std::optional<double> tolerance_ms;  // unset: one frame period of each golden
  golden::FrameTolerance frames;
  std::vector<SuiteCase> cases;

  std::string GoldenDir(const SuiteCase& c) const { return dir + "/" + c.id; }
};

// Reads <dir>/suite.json. Throws Error "regress.manifest" naming the file and field (unknown field, wrong
// type, missing id/emotion/text-or-timings, duplicate id, bad size or quality, intensity outside [0, 1], beats
// not a boolean, a timings or audio file that does not exist), "io.read" when it cannot be read.
Suite LoadSuite(const std::string& dir);

}  // namespace gesture::regress
