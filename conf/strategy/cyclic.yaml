# @package _global_
# The paper's training: 20 cycles 1 -> 2 -> 3 -> 1 (the reference of pretraining_rule.md).
task:
  train_order: cyclic
