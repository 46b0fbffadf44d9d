<!-- Haru-like tabletop robot (MJCF, MuJoCo 2.2.2).
     Frame: x forward (the robot faces +x), y left, z up; the base sits on the table at z = 0.
     Kinematics, axes and limits mirror haru.urdf joint by joint; see README.md for provenance. -->
<mujoco model="haru">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002"/>

  <default>
    <default class="haru">
      <joint limited="true"/>
      <geom solref="0.005 1"/>
      <default class="visual">
        <geom type="cylinder" contype="0" conaffinity="0" group="2"/>
      </default>
      <default class="collision">
        <geom type="cylinder" contype="1" conaffinity="1" group="3" rgba="0.8 0.3 0.3 0.4"/>
      </default>
      <!-- Joint dynamics: armature is the reflected rotor inertia of a geared servo, damping its back-EMF and
           gearbox losses. Together with the actuator kp they set a critically-damped-ish ~0.1-0.2 s response.
           The neck joints carry the head above their axes (an inverted pendulum); their stiffness is a
           gravity-balance spring equal to the measured gravity slope (m*g*l), so the P-only servo has no droop. -->
      <default class="base_yaw">
        <joint type="hinge" axis="0 0 1" range="-1.5708 1.5708" damping="0.30" armature="0.004" frictionloss="0.01"/>
        <position kp="3.8" ctrlrange="-1.5708 1.5708" forcerange="-3.0 3.0"/>
      </default>
      <default class="neck_pitch">
        <joint type="hinge" axis="0 1 0" range="-0.6 0.6" damping="0.75" armature="0.016" frictionloss="0.01" stiffness="0.66"/>
        <position kp="10" ctrlrange="-0.6 0.6" forcerange="-3.0 3.0"/>
      </default>
      <default class="neck_roll">
        <joint type="hinge" axis="1 0 0" range="-0.3 0.3" damping="1.0" armature="0.022" frictionloss="0.01" stiffness="0.44"/>
        <position kp="13.3" ctrlrange="-0.3 0.3" forcerange="-2.0 2.0"/>
      </default>
      <default class="eye_yaw">
        <joint type="hinge" axis="0 0 1" range="-0.3 0.3" damping="0.26" armature="0.0068" frictionloss="0.001"/>
        <position kp="3.33" ctrlrange="-0.3 0.3" forcerange="-0.5 0.5"/>
      </default>
      <default class="eye_roll">
        <joint type="hinge" axis="1 0 0" range="-0.5 0.5" damping="0.155" armature="0.004" frictionloss="0.001"/>
        <position kp="2.0" ctrlrange="-0.5 0.5" forcerange="-0.5 0.5"/>
      </default>
      <default class="eye_stroke">
        <joint type="slide" axis="1 0 0" range="-0.015 0.015" damping="26" armature="0.6" frictionloss="0.02"/>
        <position kp="333" ctrlrange="-0.015 0.015" forcerange="-5.0 5.0"/>
      </default>
    </default>
  </default>

  <asset>
    <material name="shell" rgba="0.95 0.95 0.93 1" specular="0.6" shininess="0.7"/>
    <material name="trim" rgba="0.72 0.75 0.79 1" specular="0.5" shininess="0.6"/>
    <material name="dark" rgba="0.13 0.14 0.16 1" specular="0.4" shininess="0.8"/>
    <material name="bezel" rgba="0.08 0.08 0.10 1" specular="0.7" shininess="0.9"/>
    <material name="left_eye_screen" rgba="0.30 0.78 0.95 1" emission="0.6" specular="0.2" shininess="0.9"/>
    <material name="right_eye_screen" rgba="0.30 0.78 0.95 1" emission="0.6" specular="0.2" shininess="0.9"/>
    <material name="glint" rgba="1 1 1 1" emission="1"/>
    <material name="eye_ring" rgba="0.35 0.65 1.00 1" emission="0.35" specular="0.5" shininess="0.8"/>
    <material name="mouth" rgba="0.45 0.85 1.00 1" emission="0.8"/>
  </asset>

  <contact>
    <!-- Grandparent/grandchild pairs that overlap by design inside the head shell. -->
    <exclude body1="body_link" body2="head_link"/>
    <exclude body1="head_link" body2="left_eye_link"/>
    <exclude body1="head_link" body2="right_eye_link"/>
    <!-- Both eyes turned fully inward touch at the front rims; the real robot's gaze code never crosses them. -->
    <exclude body1="left_eye_link" body2="right_eye_link"/>
  </contact>

  <worldbody>
    <body name="base_link" childclass="haru">
      <inertial pos="0 0 0.025" mass="1.5" diaginertia="0.0042 0.0042 0.0075"/>
      <geom name="base_foot" class="visual" size="0.104 0.006" pos="0 0 0.006" material="dark"/>
      <geom name="base_dome" class="visual" type="ellipsoid" size="0.100 0.100 0.050" pos="0 0 0.012" material="shell"/>
      <geom name="base_trim" class="visual" size="0.1015 0.002" pos="0 0 0.016" material="trim"/>
      <geom name="base_collision" class="collision" size="0.10 0.0225" pos="0 0 0.0225"/>

      <body name="body_link" pos="0 0 0.055">
        <joint name="base_yaw" class="base_yaw"/>
        <inertial pos="0 0 0.05" mass="0.9" diaginertia="0.0017 0.0016 0.0010"/>
        <geom name="waist_ring" class="visual" size="0.050 0.006" pos="0 0 0.004" material="trim"/>
        <geom name="torso" class="visual" type="ellipsoid" size="0.050 0.056 0.080" pos="0 0 0.050" material="shell"/>
        <geom name="mouth" class="visual" type="capsule" fromto="0.0465 -0.018 0.075 0.0465 0.018 0.075" size="0.0045" material="mouth"/>
        <geom name="neck_column" class="visual" size="0.019 0.012" pos="0 0 0.125" material="trim"/>
        <geom name="torso_collision" class="collision" size="0.052 0.06" pos="0 0 0.06"/>

        <body name="neck_link" pos="0 0 0.135">
          <joint name="neck_pitch" class="neck_pitch"/>
          <inertial pos="0 0 0.01" mass="0.12" diaginertia="4e-5 4e-5 3e-5"/>
          <geom name="neck_hub" class="visual" type="capsule" fromto="0 -0.02 0 0 0.02 0" size="0.016" material="trim"/>
          <geom name="neck_collision" class="collision" type="sphere" size="0.02"/>

          <body name="head_link" pos="0 0 0.02">
            <joint name="neck_roll" class="neck_roll"/>
            <inertial pos="-0.0105 0 0.04" mass="0.8" diaginertia="0.00188 0.00077 0.00197"/>
            <geom name="head_shell" class="visual" type="ellipsoid" size="0.052 0.098 0.046" pos="0 0 0.042" material="shell"/>
            <geom name="head_collision" class="collision" type="ellipsoid" size="0.052 0.098 0.046" pos="0 0 0.042"/>

            <body name="left_eye_yaw_link" pos="0 0.05 0.045">
              <joint name="left_eye_yaw" class="eye_yaw"/>
              <inertial pos="0 0 0" mass="0.02" diaginertia="2e-6 2e-6 2e-6"/>
              <body name="left_eye_roll_link" pos="0.01 0 0">
                <joint name="left_eye_roll" class="eye_roll"/>
                <inertial pos="0 0 0" mass="0.02" diaginertia="2e-6 2e-6 2e-6"/>
                <body name="left_eye_link" pos="0 0 0">
                  <joint name="left_eye_stroke" class="eye_stroke"/>
                  <inertial pos="0.03 0 0" mass="0.1" diaginertia="6.5e-5 7.3e-5 7.3e-5"/>
                  <geom name="left_eye_tube" class="visual" fromto="-0.015 0 0 0.058 0 0" size="0.036" material="shell"/>
                  <geom name="left_eye_ring" class="visual" fromto="0.050 0 0 0.058 0 0" size="0.0385" material="eye_ring"/>
                  <geom name="left_eye_bezel" class="visual" fromto="0.058 0 0 0.064 0 0" size="0.036" material="bezel"/>
                  <geom name="left_eye_screen" class="visual" fromto="0.064 0 0 0.0655 0 0" size="0.027" material="left_eye_screen"/>
                  <geom name="left_eye_glint" class="visual" type="ellipsoid" size="0.001 0.0055 0.0055" pos="0.0660 0.009 0.010" material="glint"/>
                  <geom name="left_eye_collision" class="collision" fromto="0.0 0 0 0.0655 0 0" size="0.036"/>
                </body>
              </body>
            </body>

            <body name="right_eye_yaw_link" pos="0 -0.05 0.045">
              <joint name="right_eye_yaw" class="eye_yaw"/>
              <inertial pos="0 0 0" mass="0.02" diaginertia="2e-6 2e-6 2e-6"/>
              <body name="right_eye_roll_link" pos="0.01 0 0">
                <joint name="right_eye_roll" class="eye_roll"/>
                <inertial pos="0 0 0" mass="0.02" diaginertia="2e-6 2e-6 2e-6"/>
                <body name="right_eye_link" pos="0 0 0">
                  <joint name="right_eye_stroke" class="eye_stroke"/>
                  <inertial pos="0.03 0 0" mass="0.1" diaginertia="6.5e-5 7.3e-5 7.3e-5"/>
                  <geom name="right_eye_tube" class="visual" fromto="-0.015 0 0 0.058 0 0" size="0.036" material="shell"/>
                  <geom name="right_eye_ring" class="visual" fromto="0.050 0 0 0.058 0 0" size="0.0385" material="eye_ring"/>
                  <geom name="right_eye_bezel" class="visual" fromto="0.058 0 0 0.064 0 0" size="0.036" material="bezel"/>
                  <geom name="right_eye_screen" class="visual" fromto="0.064 0 0 0.0655 0 0" size="0.027" material="right_eye_screen"/>
                  <geom name="right_eye_glint" class="visual" type="ellipsoid" size="0.001 0.0055 0.0055" pos="0.0660 0.009 0.010" material="glint"/>
                  <geom name="right_eye_collision" class="collision" fromto="0.0 0 0 0.0655 0 0" size="0.036"/>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
  </worldbody>

  <actuator>
    <position name="base_yaw" joint="base_yaw" class="base_yaw"/>
    <position name="neck_pitch" joint="neck_pitch" class="neck_pitch"/>
    <position name="neck_roll" joint="neck_roll" class="neck_roll"/>
    <position name="left_eye_yaw" joint="left_eye_yaw" class="eye_yaw"/>
    <position name="right_eye_yaw" joint="right_eye_yaw" class="eye_yaw"/>
    <position name="left_eye_roll" joint="left_eye_roll" class="eye_roll"/>
    <position name="right_eye_roll" joint="right_eye_roll" class="eye_roll"/>
    <position name="left_eye_stroke" joint="left_eye_stroke" class="eye_stroke"/>
    <position name="right_eye_stroke" joint="right_eye_stroke" class="eye_stroke"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0 0 0 0 0 0 0 0 0" ctrl="0 0 0 0 0 0 0 0 0"/>
  </keyframe>
</mujoco>
