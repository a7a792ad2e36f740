# A planar two-link arm in the vertical x-z plane (neuroarm's own, not the paper's).
defaults:
  - base_arm
  - _self_
name: twolink
model: twolink
ee_body: EE
home_keyframe: home       # 0.4 0.8 rad
adapted_joints: [0, 1]
torque_limits: null       # N m per joint; none known for this arm (set one to use guards.torque_limits)
targets:
  perturbed_joints: [0, 1]
  perturbation: 0.6
  limit_margin: 0.2
  z_min: 0.2
  radius_min: 0.15
  min_separation: 0.15
  max_draws: 100000
  box_half_width: null    # m: keep only targets within this of the home pose's end-effector
                          # position on every axis (conf/geometry/reference.yaml); null: no box
input_scaling:
  mode: calibrate         # joint_range needs velocity_bounds measured for this arm
  velocity_bounds: null   # rad/s per adapted joint, with mode=joint_range
  range_margin: 0.1       # rad past each limited joint's range, with mode=joint_range
  means: null
  variances: null
  calibration_cycles: 1   # PD-only visits of the targets the scaling is fitted to
  calibration_load: run   # run: under the run's load; none: the unloaded PD reach
  n_std: 2.0
  min_variance: 1.0e-3
