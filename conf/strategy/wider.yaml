# @package _global_
# Training over 6 targets (the run's 3 test targets and 3 more drawn after them), testing
# on the first 3 only.
n_targets: 6
task:
  test_targets: 3
