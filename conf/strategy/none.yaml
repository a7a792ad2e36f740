# @package _global_
# No training phase (Fig 5 C's protocol: conf/task/test_only.yaml's keys).
task:
  name: test_only
  train_phase: false
