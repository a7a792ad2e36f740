# Kinova Jaco2, 6 DOF (the-paper.md#jaco2); MJCF shipped in neuroarm/models/jaco2.xml.
defaults:
  - base_arm
  - _self_
name: jaco2
model: jaco2              # a shipped model name or a path to an MJCF file
ee_body: EE
home_keyframe: home       # start angles 2.0 3.14 1.57 4.71 0.0 3.04
adapted_joints: [0, 1, 2, 3, 4]   # choice: the reference example adapts the first 5
torque_limits: [30.5, 30.5, 30.5, 6.8, 6.8, 6.8]  # N m, real Jaco2 peaks; used only with guards.torque_limits=true
targets:                  # the region's other keys at their declared defaults (neuroarm.task.targets.PARAMS)
  perturbed_joints: [0, 1, 2, 3, 4]
  z_min: 0.25             # m
  radius_min: 0.25        # m, horizontal distance from the base axis
input_scaling:            # the other keys at their declared defaults (neuroarm.adaptation.scaling.PARAMS)
  # joint_range: continuous joints (0, 3, 4) wrap into one turn around home (variance pi),
  #   limited joints (1, 2) span their MJCF range, velocities span ±velocity_bounds: no
  #   joint angle ever clips (src/neuroarm/studies/input_scaling/input_scaling_rule.md)
  mode: joint_range
  # rad/s per adapted joint: 1.5 x the 0.99 quantile of |dq| on the PD-only visit,
  # rounded up to 0.5 (src/neuroarm/data/velocity_bounds.md, analysis/velocity_bounds.py);
  # only faster velocities clip
  velocity_bounds: [3.0, 4.0, 3.0, 2.0, 3.0]
