# @package _global_
# The causes study (src/neuroarm/studies/causes/causes_rule.md): each row is one sweep over
# the target region and the input scaling; the reach criterion (task.dwell_steps), the
# row's values and the seed are given beside it (`make causes` runs every row and seed).
experiment_name: causes
n_targets: 3
n_neurons: 5000
learning_rate: 5.0e-5
record:
  plots: false
hydra:
  sweeper:
    params:
      geometry: mid,spec,reference
      arm.input_scaling.mode: joint_range,calibrate
