<!--
  A planar two-link arm of neuroarm's own, moving in the vertical x-z plane
  (both hinges about y), so gravity and the load act on both joints. It is a
  second arm for composing configs and fast tests, not part of the paper.
  Angles in radians, lengths in metres, masses in kilograms.
-->
<mujoco model="twolink">
  <compiler angle="radian" autolimits="true"/>
  <option timestep="0.001" integrator="Euler"/>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.75 0.82 0.9" rgb2="0.3 0.35 0.45"
             width="256" height="256"/>
    <material name="target" rgba="0.9 0.2 0.2 1" emission="0.7"/>
  </asset>

  <default>
    <geom type="capsule" contype="0" conaffinity="0" rgba="0.25 0.25 0.3 1"/>
    <joint type="hinge" axis="0 1 0" damping="0" armature="0"/>
    <motor gear="1"/>
  </default>

  <worldbody>
    <light pos="0 -1 2" dir="0 0.5 -1" diffuse="0.8 0.8 0.8"/>
    <body name="link1" pos="0 0 0">
      <inertial pos="0 0 0.25" mass="1.0" diaginertia="0.021 0.021 0.001"/>
      <joint name="joint0" range="-2.5 2.5"/>
      <geom fromto="0 0 0 0 0 0.5" size="0.03"/>
      <body name="link2" pos="0 0 0.5">
        <inertial pos="0 0 0.2" mass="0.6" diaginertia="0.008 0.008 0.0005"/>
        <joint name="joint1" range="-2.6 2.6"/>
        <geom fromto="0 0 0 0 0 0.4" size="0.025"/>
        <body name="EE" pos="0 0 0.4">
          <!-- massless, with its (zero) centre of mass at its origin, where
                         xfrc_applied acts: MuJoCo would otherwise place it elsewhere -->
                    <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
                    <site name="EE" size="0.01" rgba="0.9 0.6 0.1 1"/>
        </body>
      </body>
    </body>
    <body name="target" mocap="true" pos="0 0 -1">
      <geom type="sphere" size="0.025" density="0" material="target"/>
    </body>
  </worldbody>

  <actuator>
    <motor name="joint0" joint="joint0"/>
    <motor name="joint1" joint="joint1"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="0.4 0.8"/>
  </keyframe>
</mujoco>
