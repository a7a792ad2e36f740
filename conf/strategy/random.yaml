# @package _global_
# The same number of training tasks over the same targets, in random order.
task:
  train_order: random
