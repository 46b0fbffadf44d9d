// Pose sequence JSON (sim/pose_sequence.h, docs/pose-sequence-format.md) against Haru's MJCF model, then sampled
// at the frame times `gesture play --poses` would use (capped at 100 samples).
#include <algorithm>
#include <cmath>
#include <vector>

#include "core/paths.h"
#include "fuzz_support.h"
#include "sim/pose_sequence.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gesture::sim::SimModel model = gesture::sim::SimModel::Load(gesture::DataPath("robots/haru/scene.xml"));
  const std::string text = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto seq = gesture::sim::PoseSequence::Parse(text, "fuzz.json", model);
    std::vector<double> targets(model.joints().size());
    const double d = seq.duration_s();
    for (int i = -1; i <= 100; ++i) seq.TargetsAt(d * i / 100.0, targets);
  });
  return 0;
}
