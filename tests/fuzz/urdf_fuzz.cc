// A robot's URDF (animation/robot_limits.h, animation/kinematics.h): the joint limits that lint, the library and
// the studio check clips against, and the kinematic tree the BVH export walks, both parsed from the same text as
// their loaders read the file; the tree then exports a short motion of every joint.
#include "animation/kinematics.h"
#include "animation/robot_limits.h"
#include "fuzz_support.h"
#include "interchange/bvh.h"
#include "interchange/joint_motion.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text = gesture::fuzz::Bytes(data, size);
  gesture::fuzz::RejectsCleanly([&] {
    const auto limits = gesture::animation::ParseRobotLimits(text, "fuzz.urdf");
    for (const auto& joint : limits.joints) (void)limits.Find(joint.name);
  });
  gesture::fuzz::RejectsCleanly([&] {
    const auto kinematics = gesture::animation::ParseRobotKinematics(text, "fuzz.urdf");
    gesture::interchange::JointMotion motion;
    for (const auto& joint : kinematics.joints)
      if (joint.kind != gesture::animation::KinematicJointKind::kFixed) motion.joint_names.push_back(joint.name);
    motion.fps = 10.0;
    motion.time_s = {0.0, 0.1, 0.2};
    motion.position.assign(3, std::vector<double>(motion.joint_names.size(), 0.1));
    motion.velocity.assign(3, std::vector<double>(motion.joint_names.size(), 0.0));
    (void)gesture::interchange::MotionToBvh(kinematics, motion);
  });
  return 0;
}
