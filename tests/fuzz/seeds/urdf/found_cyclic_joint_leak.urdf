<?xml version="1.0"?>
<!-- Haru-like tabletop robot. Frame: x forward (the robot faces +x), y left, z up; the base sits on the table at z = 0.
     Kinematics, axes and limits are mirrored joint by joint in haru.xml; README.md gives the provenance of every number.
     URDF has no ellipsoid or capsule, so rounded shells are approximated by cylinders and spheres here. -->
<robot name="haru">
  <material name="shell"><color rgba="0.95 0.95 0.93 1"/></material>
  <material name="trim"><color rgba="0.72 0.75 0.79 1"/></material>
  <material name="dark"><color rgba="0.13 0.14 0.16 1"/></material>
  <material name="bezel"><color rgba="0.08 0.08 0.10 1"/></material>
  <material name="eye_screen"><color rgba="0.30 0.78 0.95 1"/></material>
  <material name="eye_ring"><color rgba="0.35 0.65 1.00 1"/></material>
  <material name="mouth"><color rgba="0.45 0.85 1.00 1"/></material>
  <link name="base_link">
    <inertial>
      <origin xyz="0 0 0.025" rpy="0 0 0"/>
      <mass value="1.5"/>
      <inertia ixx="0.0042" ixy="0" ixz="0" iyy="0.0042" iyz="0" izz="0.0075"/>
    </inertial>
    <visual name="base_foot">
      <origin xyz="0 0 0.006" rpy="0 0 0"/>
      <geometry><cylinder radius="0.104" length="0.012"/></geometry>
      <material name="dark"/>
    </visual>
    <visual name="base_dome">
      <origin xyz="0 0 0.037" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.05"/></geometry>
      <material name="shell"/>
    </visual>
    <collision name="base_collision">
      <origin xyz="0 0 0.0225" rpy="0 0 0"/>
      <geometry><cylinder radius="0.1" length="0.045"/></geometry>
    </collision>
  </link>
  <!-- base rotation; positive turns to the robot's left -->
  <joint name="base_yaw" type="revolute">
    <parent link="base_link"/>
    <child link="body_link"/>
    <origin xyz="0 0 0.055" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-1.5708" upper="1.5708" effort="3.0" velocity="2.5"/>
    <dynamics damping="0.3" friction="0.01"/>
  </joint>
  <link name="body_link">
    <inertial>
      <origin xyz="0 0 0.05" rpy="0 0 0"/>
      <mass value="0.9"/>
      <inertia ixx="0.0017" ixy="0" ixz="0" iyy="0.0016" iyz="0" izz="0.001"/>
    </inertial>
    <visual name="torso">
      <origin xyz="0 0 0.055" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052" length="0.15"/></geometry>
      <material name="shell"/>
    </visual>
    <visual name="mouth">
      <origin xyz="0.05 0 0.075" rpy="0 0 0"/>
      <geometry><box size="0.008 0.036 0.009"/></geometry>
      <material name="mouth"/>
    </visual>
    <visual name="neck_column">
      <origin xyz="0 0 0.125" rpy="0 0 0"/>
      <geometry><cylinder radius="0.019" length="0.024"/></geometry>
      <material name="trim"/>
    </visual>
    <collision name="torso_collision">
      <origin xyz="0 0 0.06" rpy="0 0 0"/>
      <geometry><cylinder radius="0.052" length="0.12"/></geometry>
    </collision>
  </link>
  <!-- neck lean; positive leans the head forward/down -->
  <joint name="neck_pitch" type="revolute">
    <parent link="head_link"/>
    <child link="neck_link"/>
    <origin xyz="0 0 0.135" rpy="0 0 0"/>
    <axis xyz="0 1 0"/>
    <limit lower="-0.6" upper="0.6" effort="3.0" velocity="2.5"/>
    <dynamics damping="0.75" friction="0.01"/>
  </joint>
  <link name="neck_link">
    <inertial>
      <origin xyz="0 0 0.01" rpy="0 0 0"/>
      <mass value="0.12"/>
      <inertia ixx="4e-05" ixy="0" ixz="0" iyy="4e-05" iyz="0" izz="3e-05"/>
    </inertial>
    <visual name="neck_hub">
      <origin xyz="0 0 0" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.016" length="0.04"/></geometry>
      <material name="trim"/>
    </visual>
    <collision name="neck_collision">
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <geometry><sphere radius="0.02"/></geometry>
    </collision>
  </link>
  <!-- head tilt; right-hand rule about +x -->
  <joint name="neck_roll" type="revolute">
    <parent link="neck_link"/>
    <child link="head_link"/>
    <origin xyz="0 0 0.02" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.3" upper="0.3" effort="2.0" velocity="2.5"/>
    <dynamics damping="1.0" friction="0.01"/>
  </joint>
  <link name="head_link">
    <inertial>
      <origin xyz="-0.0105 0 0.04" rpy="0 0 0"/>
      <mass value="0.8"/>
      <inertia ixx="0.00188" ixy="0" ixz="0" iyy="0.00077" iyz="0" izz="0.00197"/>
    </inertial>
    <visual name="head_shell">
      <origin xyz="0 0 0.042" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.05" length="0.18"/></geometry>
      <material name="shell"/>
    </visual>
    <collision name="head_collision">
      <origin xyz="0 0 0.042" rpy="1.5707963 0 0"/>
      <geometry><cylinder radius="0.046" length="0.19"/></geometry>
    </collision>
  </link>
  <!-- left eye yaw; positive turns the eye to the robot's left -->
  <joint name="left_eye_yaw" type="revolute">
    <parent link="head_link"/>
    <child link="left_eye_yaw_link"/>
    <origin xyz="0 0.05 0.045" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.3" effort="0.5" velocity="4.0"/>
    <dynamics damping="0.26" friction="0.001"/>
  </joint>
  <link name="left_eye_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-06" ixy="0" ixz="0" iyy="2e-06" iyz="0" izz="2e-06"/>
    </inertial>
  </link>
  <!-- left eye roll about the tube axis; right-hand rule about +x -->
  <joint name="left_eye_roll" type="revolute">
    <parent link="left_eye_yaw_link"/>
    <child link="left_eye_roll_link"/>
    <origin xyz="0.01 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="0.5" velocity="4.0"/>
    <dynamics damping="0.155" friction="0.001"/>
  </joint>
  <link name="left_eye_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-06" ixy="0" ixz="0" iyy="2e-06" iyz="0" izz="2e-06"/>
    </inertial>
  </link>
  <!-- left eye stroke; positive slides the eye out of the head, forward -->
  <joint name="left_eye_stroke" type="prismatic">
    <parent link="left_eye_roll_link"/>
    <child link="left_eye_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.015" upper="0.015" effort="5.0" velocity="0.15"/>
    <dynamics damping="26" friction="0.02"/>
  </joint>
  <link name="left_eye_link">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="6.5e-05" ixy="0" ixz="0" iyy="7.3e-05" iyz="0" izz="7.3e-05"/>
    </inertial>
    <visual name="left_eye_tube">
      <origin xyz="0.0215 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.036" length="0.073"/></geometry>
      <material name="shell"/>
    </visual>
    <visual name="left_eye_ring">
      <origin xyz="0.054 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.0385" length="0.008"/></geometry>
      <material name="eye_ring"/>
    </visual>
    <visual name="left_eye_bezel">
      <origin xyz="0.061 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.036" length="0.006"/></geometry>
      <material name="bezel"/>
    </visual>
    <visual name="left_eye_screen">
      <origin xyz="0.06475 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.027" length="0.0015"/></geometry>
      <material name="eye_screen"/>
    </visual>
    <collision name="left_eye_collision">
      <origin xyz="0.03275 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.036" length="0.0655"/></geometry>
    </collision>
  </link>
  <!-- right eye yaw; positive turns the eye to the robot's left -->
  <joint name="right_eye_yaw" type="revolute">
    <parent link="head_link"/>
    <child link="right_eye_yaw_link"/>
    <origin xyz="0 -0.05 0.045" rpy="0 0 0"/>
    <axis xyz="0 0 1"/>
    <limit lower="-0.3" upper="0.3" effort="0.5" velocity="4.0"/>
    <dynamics damping="0.26" friction="0.001"/>
  </joint>
  <link name="right_eye_yaw_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-06" ixy="0" ixz="0" iyy="2e-06" iyz="0" izz="2e-06"/>
    </inertial>
  </link>
  <!-- right eye roll about the tube axis; right-hand rule about +x -->
  <joint name="right_eye_roll" type="revolute">
    <parent link="right_eye_yaw_link"/>
    <child link="right_eye_roll_link"/>
    <origin xyz="0.01 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.5" upper="0.5" effort="0.5" velocity="4.0"/>
    <dynamics damping="0.155" friction="0.001"/>
  </joint>
  <link name="right_eye_roll_link">
    <inertial>
      <origin xyz="0 0 0" rpy="0 0 0"/>
      <mass value="0.02"/>
      <inertia ixx="2e-06" ixy="0" ixz="0" iyy="2e-06" iyz="0" izz="2e-06"/>
    </inertial>
  </link>
  <!-- right eye stroke; positive slides the eye out of the head, forward -->
  <joint name="right_eye_stroke" type="prismatic">
    <parent link="right_eye_roll_link"/>
    <child link="right_eye_link"/>
    <origin xyz="0 0 0" rpy="0 0 0"/>
    <axis xyz="1 0 0"/>
    <limit lower="-0.015" upper="0.015" effort="5.0" velocity="0.15"/>
    <dynamics damping="26" friction="0.02"/>
  </joint>
  <link name="right_eye_link">
    <inertial>
      <origin xyz="0.03 0 0" rpy="0 0 0"/>
      <mass value="0.1"/>
      <inertia ixx="6.5e-05" ixy="0" ixz="0" iyy="7.3e-05" iyz="0" izz="7.3e-05"/>
    </inertial>
    <visual name="right_eye_tube">
      <origin xyz="0.0215 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.036" length="0.073"/></geometry>
      <material name="shell"/>
    </visual>
    <visual name="right_eye_ring">
      <origin xyz="0.054 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.0385" length="0.008"/></geometry>
      <material name="eye_ring"/>
    </visual>
    <visual name="right_eye_bezel">
      <origin xyz="0.061 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.036" length="0.006"/></geometry>
      <material name="bezel"/>
    </visual>
    <visual name="right_eye_screen">
      <origin xyz="0.06475 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.027" length="0.0015"/></geometry>
      <material name="eye_screen"/>
    </visual>
    <collision name="right_eye_collision">
      <origin xyz="0.03275 0 0" rpy="0 1.5707963 0"/>
      <geometry><cylinder radius="0.036" length="0.0655"/></geometry>
    </collision>
  </link>
</robot>
