# @package _global_
# Twice the paper's training cycles.
task:
  train_cycles: 40
