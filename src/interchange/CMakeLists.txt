# Exports of the robot's joint motion in formats other tools read: BVH (Blender, GENEA visualizer) and ROS 2
# trajectory_msgs/JointTrajectory as JSON. GL-free: works from a recorded joint trajectory and the URDF.
add_library(gesture_interchange STATIC joint_motion.cc bvh.cc joint_trajectory_json.cc)
target_link_libraries(gesture_interchange PUBLIC gesture_animation gesture_core nlohmann_json::nlohmann_json
                      PRIVATE Eigen3::Eigen)
