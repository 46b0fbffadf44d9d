// The beat styles of a library index ("beats", animation/beat_style.h, docs/animation-format.md "Beat styles"):
// the input is the "beats" section of a small real index (the shipped idle clip and one shipped clip in every
// emotion's single bin, named by absolute path), read and checked against Haru's URDF as `gesture lint` and
// LoadLibrary do (LoadLibrary reads a file: the index goes through a scratch file); the styles that pass then build
// beat curves the way the beat layer does.
#include <cmath>
#include <nlohmann/json.hpp>

#include "animation/beat_style.h"
#include "animation/library.h"
#include "animation/robot_limits.h"
#include "core/emotion.h"
#include "core/json_util.h"
#include "core/paths.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace gesture::animation;
  static const RobotLimits robot = LoadRobotLimits(gesture::DataPath("robots/haru/haru.urdf"));
  static const gesture::fuzz::ScratchFile file("library.json");
  static const nlohmann::json index = [] {
    nlohmann::json doc = {{"format", "gesture-library/1"},
                          {"name", "fuzz"},
                          {"bins", {{{"name", "all"}, {"min", 0.0}, {"max", 1.0}}}},
                          {"idle", gesture::DataPath("animations/idle_breathing.json")}};
    for (gesture::Emotion e : gesture::kAllEmotions)
      doc["clips"][gesture::EmotionName(e)]["all"] = gesture::DataPath("animations/neutral_mid.json");
    return doc;
  }();
  const std::string text = gesture::fuzz::Bytes(data, size);
  nlohmann::json doc = index;
  try {
    doc["beats"] = gesture::ParseJsonText(text, "beats.json", "library.parse");
  } catch (const gesture::Error&) {
    return 0;
  }
  const std::string index_text = doc.dump();
  const std::string& index_path = file.Write(reinterpret_cast<const uint8_t*>(index_text.data()), index_text.size());
  (void)LintLibraryText(index_text, index_path, robot);
  gesture::fuzz::RejectsCleanly([&] {
    const Library library = LoadLibrary(index_path, robot);
    for (gesture::Emotion e : gesture::kAllEmotions) {
      const BeatStyle* style = library.BeatStyleFor(e);
      if (!style) continue;
      const BeatCurve curve = BuildBeatCurve(*style, {{.time_ms = 400, .strength = 0.8},
                                                      {.time_ms = 750},
                                                      {.time_ms = 900, .strength = 0.1},
                                                      {.time_ms = 2500, .strength = 0.5, .new_run = true}});
      for (int t = 0; t < 3000; t += 50) (void)curve.WeightAt(t);
    }
  });
  return 0;
}
