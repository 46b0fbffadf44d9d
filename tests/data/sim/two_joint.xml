<!-- Test fixture: one hinge and one slide joint with position actuators (not a robot of the library). -->
<mujoco model="two_joint">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.002"/>
  <worldbody>
    <light pos="0 0 2"/>
    <geom name="floor" type="plane" size="1 1 0.1"/>
    <body name="arm" pos="0 0 0.2">
      <joint name="hinge" type="hinge" axis="0 0 1" range="-1 1" damping="0.05"/>
      <geom name="arm_geom" type="capsule" fromto="0 0 0 0.1 0 0" size="0.02" mass="0.2"/>
      <body name="slider" pos="0.1 0 0">
        <joint name="slide" type="slide" axis="1 0 0" range="-0.02 0.02" damping="2"/>
        <geom name="slider_geom" type="box" size="0.01 0.01 0.01" mass="0.05"/>
      </body>
    </body>
  </worldbody>
  <actuator>
    <position name="hinge" joint="hinge" kp="2" ctrlrange="-1 1"/>
    <position name="slide" joint="slide" kp="100" ctrlrange="-0.02 0.02"/>
  </actuator>
  <keyframe>
    <key name="home" qpos="0 0"/>
    <key name="bent" qpos="0.5 0.01"/>
  </keyframe>
</mujoco>
