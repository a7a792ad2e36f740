<!--
  Kinova Jaco2 (6 DOF, fingers left out), written for neuroarm from the public
  reference model's kinematic and inertial parameters (docs/explanation/the-paper.md#jaco2).

  The inertials are explicit, so the capsules below are for looks only: they
  carry no mass (explicit <inertial> wins) and take part in no contact.
  Angles in radians, lengths in metres, masses in kilograms.
-->
<mujoco model="jaco2">
  <compiler angle="radian" balanceinertia="true" autolimits="true"/>
  <option timestep="0.001" integrator="Euler"/>

  <asset>
    <texture name="sky" type="skybox" builtin="gradient" rgb1="0.75 0.82 0.9" rgb2="0.3 0.35 0.45"
             width="256" height="256"/>
    <material name="target" rgba="0.9 0.2 0.2 1" emission="0.7"/>
  </asset>

  <default>
    <geom type="capsule" contype="0" conaffinity="0" rgba="0.25 0.25 0.3 1"/>
    <joint type="hinge" damping="0" armature="0"/>
    <motor gear="1"/>
  </default>

  <worldbody>
    <light pos="0 -1 2" dir="0 0.5 -1" diffuse="0.8 0.8 0.8"/>
    <geom name="floor" type="plane" size="1 1 0.01" rgba="0.9 0.9 0.9 1"/>
    <body name="base_link" pos="0 0 0">
      <inertial pos="0 0 0.1255" mass="1.226" diaginertia="0.25 0.25 0.25"/>
      <geom type="cylinder" fromto="0 0 0 0 0 0.157" size="0.045"/>
      <body name="link1" pos="0 0 0.157">
        <inertial pos="-0.000042 -0.001285 0.112784" mass="0.754" diaginertia="0.3 0.3 0.3"/>
        <joint name="joint0" axis="0 0 -1"/>
        <geom fromto="0 0 0 0 0.0016 0.1186" size="0.04"/>
        <body name="link2" pos="0 0.0016 0.1186">
          <inertial pos="0.000014 0.009353 0.329006" mass="1.010" diaginertia="0.3 0.3 0.3"/>
          <joint name="joint1" axis="0 -1 0" ref="3.14" range="0.872665 5.41052"/>
          <geom fromto="0 0 0 0 0 0.410" size="0.04"/>
          <body name="link3" pos="0 0 0.410">
            <inertial pos="-0.000039 -0.018069 0.15327" mass="0.559" diaginertia="0.275 0.275 0.275"/>
            <joint name="joint2" axis="0 1 0" ref="3.14" range="0.331613 5.95157"/>
            <geom fromto="0 0 0 0 -0.0115 0.2072" size="0.035"/>
            <body name="link4" pos="0 -0.0115 0.2072">
              <inertial pos="0 0.032302 0.059705" mass="0.417" diaginertia="0.175 0.175 0.175"/>
              <joint name="joint3" axis="0 0 -1"/>
              <geom fromto="0 0 0 0 0.037 0.0641" size="0.03"/>
              <body name="link5" pos="0 0.037 0.0641">
                <inertial pos="0 0.035545 0.057833" mass="0.417" diaginertia="0.175 0.175 0.175"/>
                <joint name="joint4" axis="0 -1.9 -1.1"/>
                <geom fromto="0 0 0 0 0.037 0.0641" size="0.03"/>
                <body name="link6" pos="0 0.037 0.0641">
                  <inertial pos="0.00003 -0.00684 0.08222" mass="0.727" diaginertia="0.025 0.025 0.025"/>
                  <joint name="joint5" axis="0 0 -1"/>
                  <geom fromto="0 0 0 0 0 0.12" size="0.03"/>
                  <!-- massless end-effector point: no geom, so no mass -->
                  <body name="EE" pos="0 0 0.12">
                    <!-- massless, with its (zero) centre of mass at its origin, where
                         xfrc_applied acts: MuJoCo would otherwise place it elsewhere -->
                    <inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/>
                    <site name="EE" size="0.01" rgba="0.9 0.6 0.1 1"/>
                  </body>
                </body>
              </body>
            </body>
          </body>
        </body>
      </body>
    </body>
    <!-- target marker: moved by the task (mocap), no mass, no contact -->
    <body name="target" mocap="true" pos="0 0 -1">
      <geom type="sphere" size="0.025" density="0" material="target"/>
    </body>
  </worldbody>

  <actuator>
    <motor name="joint0" joint="joint0"/>
    <motor name="joint1" joint="joint1"/>
    <motor name="joint2" joint="joint2"/>
    <motor name="joint3" joint="joint3"/>
    <motor name="joint4" joint="joint4"/>
    <motor name="joint5" joint="joint5"/>
  </actuator>

  <keyframe>
    <key name="home" qpos="2.0 3.14 1.57 4.71 0.0 3.04"/>
  </keyframe>
</mujoco>
