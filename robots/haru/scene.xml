<!-- Review scene for the Haru-like robot: a table-like floor, sky gradient, two shadow-casting lights and the
     named cameras the renderer uses (front, three_quarter). -->
<mujoco model="haru scene">
  <include file="haru.xml"/>

  <statistic center="0 0 0.15" extent="0.4"/>

  <visual>
    <global offwidth="1920" offheight="1080" azimuth="150" elevation="-20"/>
    <quality shadowsize="4096" offsamples="4"/>
    <headlight ambient="0.25 0.25 0.27" diffuse="0.35 0.35 0.35" specular="0.05 0.05 0.05"/>
    <map znear="0.01" zfar="20" shadowclip="1.0"/>
    <rgba haze="0.85 0.88 0.92 1"/>
  </visual>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.92 0.94 0.97" rgb2="0.55 0.62 0.70" width="512" height="3072"/>
    <texture name="table" type="2d" builtin="checker" rgb1="0.80 0.74 0.66" rgb2="0.76 0.70 0.62" width="512" height="512" mark="none"/>
    <material name="table" texture="table" texrepeat="8 8" texuniform="true" reflectance="0.08" specular="0.2" shininess="0.3"/>
  </asset>

  <worldbody>
    <light name="key" pos="0.6 0.5 1.2" dir="-0.5 -0.4 -1" directional="false" castshadow="true" diffuse="0.65 0.63 0.60" specular="0.3 0.3 0.3" cutoff="45" exponent="2" attenuation="1 0 0"/>
    <light name="fill" pos="0.4 -0.7 0.9" dir="-0.35 0.7 -0.8" castshadow="true" diffuse="0.30 0.32 0.36" specular="0.1 0.1 0.1" cutoff="50"/>
    <light name="rim" pos="-0.8 0 0.8" dir="1 0 -0.7" castshadow="false" diffuse="0.25 0.25 0.28" specular="0.2 0.2 0.2"/>
    <geom name="floor" type="plane" size="1.5 1.5 0.05" material="table" condim="3"/>
    <camera name="front" mode="fixed" pos="0.56 0 0.21" xyaxes="0 1 0 -0.1065 0 0.9943" fovy="45"/>
    <camera name="three_quarter" mode="fixed" pos="0.46 0.40 0.36" xyaxes="-0.6562 0.7546 0 -0.2562 -0.2228 0.9406" fovy="45"/>
  </worldbody>
</mujoco>
