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
targets:
  perturbed_joints: [0, 1, 2, 3, 4]
  perturbation: 0.6       # rad, uniform ± around the start pose
  limit_margin: 0.2       # rad inside each limited joint's range
  z_min: 0.25             # m
  radius_min: 0.25        # m, horizontal distance from the base axis
  min_separation: 0.15    # m from the previous target
  max_draws: 100000
  box_half_width: null    # m: keep only targets within this of the home pose's end-effector
                          # position on every axis (conf/geometry/reference.yaml); null: no box
input_scaling:
  # joint_range: continuous joints (0, 3, 4) wrap into one turn around home (variance pi),
  #   limited joints (1, 2) span their MJCF range, velocities span ±velocity_bounds: no
  #   joint angle ever clips (src/neuroarm/studies/input_scaling/input_scaling_rule.md)
  # calibrate: fitted to a PD-only visit, then clipped (every record made before
  #   joint_range); fixed: the means and variances below
  mode: joint_range
  # rad/s per adapted joint: 1.5 x the 0.99 quantile of |dq| on the PD-only visit,
  # rounded up to 0.5 (src/neuroarm/data/velocity_bounds.md, analysis/velocity_bounds.py);
  # only faster velocities clip
  velocity_bounds: [3.0, 4.0, 3.0, 2.0, 3.0]
  # rad past each limited joint's MJCF range (joints 1, 2) that still spans the cube:
  # MuJoCo's limits are soft, and the load presses joints against them (the largest
  # excursion on the PD visit: src/neuroarm/data/velocity_bounds.md)
  range_margin: 0.1
  means: null             # [q..., dq...] of the adapted joints
  variances: null
  calibration_cycles: 1   # PD-only visits of the targets the scaling is fitted to
  calibration_load: run   # run: under the run's load; none: the unloaded PD reach
  n_std: 2.0              # variances = n_std * std of the calibration states
  min_variance: 1.0e-3
