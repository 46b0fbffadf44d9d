// BVH (interchange/bvh.h, docs/exports.md): a motion file parsed, then read back onto Haru's joints as the BVH
// round trip does.
#include "animation/kinematics.h"
#include "core/paths.h"
#include "fuzz_support.h"
#include "interchange/bvh.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static const gesture::animation::RobotKinematics kinematics =
      gesture::animation::LoadRobotKinematics(gesture::DataPath("robots/haru/haru.urdf"));
  const std::string text = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto bvh = gesture::interchange::ParseBvh(text, "fuzz.bvh");
    (void)bvh.NodeIndex("neck_pitch");
    (void)gesture::interchange::JointMotionFromBvh(kinematics, bvh);
  });
  return 0;
}
