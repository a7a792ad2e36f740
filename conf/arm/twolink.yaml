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
targets:                  # the region's other keys at their declared defaults
  perturbed_joints: [0, 1]
  z_min: 0.2
  radius_min: 0.15
input_scaling:            # the other keys at their declared defaults
  mode: calibrate         # joint_range needs velocity_bounds measured for this arm
  velocity_bounds: null   # rad/s per adapted joint, with mode=joint_range
