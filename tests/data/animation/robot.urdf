<?xml version="1.0"?>
<!-- Test fixture: the joint contract of the Haru-like robot (names, axes, limits) with bare links, so the
     animation tests do not depend on robots/haru/haru.urdf. Keep in step with that file's joints. -->
<robot name="haru_fixture">
  <link name="base"/>
  <link name="turntable"/>
  <link name="neck"/>
  <link name="head"/>
  <link name="left_eye_yaw_link"/>
  <link name="left_eye_roll_link"/>
  <link name="left_eye"/>
  <link name="right_eye_yaw_link"/>
  <link name="right_eye_roll_link"/>
  <link name="right_eye"/>
  <joint name="base_yaw" type="revolute">
    <parent link="base"/>
    <child link="turntable"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" velocity="2.5" effort="3.0"/>
  </joint>
  <joint name="neck_pitch" type="revolute">
    <parent link="turntable"/>
    <child link="neck"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="0.6" velocity="2.5" effort="3.0"/>
  </joint>
  <joint name="neck_roll" type="revolute">
    <parent link="neck"/>
    <child link="head"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.3" upper="0.3" velocity="2.5" effort="2.0"/>
  </joint>
  <joint name="left_eye_yaw" type="revolute">
    <parent link="head"/>
    <child link="left_eye_yaw_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.3" velocity="4.0" effort="0.5"/>
  </joint>
  <joint name="left_eye_roll" type="revolute">
    <parent link="left_eye_yaw_link"/>
    <child link="left_eye_roll_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" velocity="4.0" effort="0.5"/>
  </joint>
  <joint name="left_eye_stroke" type="prismatic">
    <parent link="left_eye_roll_link"/>
    <child link="left_eye"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.015" upper="0.015" velocity="0.15" effort="5.0"/>
  </joint>
  <joint name="right_eye_yaw" type="revolute">
    <parent link="head"/>
    <child link="right_eye_yaw_link"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.3" velocity="4.0" effort="0.5"/>
  </joint>
  <joint name="right_eye_roll" type="revolute">
    <parent link="right_eye_yaw_link"/>
    <child link="right_eye_roll_link"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" velocity="4.0" effort="0.5"/>
  </joint>
  <joint name="right_eye_stroke" type="prismatic">
    <parent link="right_eye_roll_link"/>
    <child link="right_eye"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.015" upper="0.015" velocity="0.15" effort="5.0"/>
  </joint>
</robot>
