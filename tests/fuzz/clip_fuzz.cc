// Animation clip JSON (animation/clip.h, docs/animation-format.md): parsed, validated against Haru's URDF limits
// as `gesture lint` does, and sampled across its duration as playback does.
#include <cmath>

#include "animation/clip.h"
#include "animation/robot_limits.h"
#include "animation/validate.h"
#include "core/paths.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gesture::animation::RobotLimits robot =
      gesture::animation::LoadRobotLimits(gesture::DataPath("robots/haru/haru.urdf"));
  const std::string text = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const gesture::animation::Clip clip = gesture::animation::ParseClipText(text, "fuzz.json");
    (void)gesture::animation::ValidateClip(clip, robot);
    gesture::animation::ClipSample sample;
    const double d = std::isfinite(clip.duration_s()) ? clip.duration_s() : 1.0;
    for (int i = -1; i <= 9; ++i) clip.Sample(d * i / 8.0, sample);
    (void)clip.EyesAt(d / 2);
  });
  return 0;
}
