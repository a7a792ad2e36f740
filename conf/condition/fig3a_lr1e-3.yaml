# @package _global_
# Fig 3 A: learning rate 1e-3 throughout ("about 1400 steps per task").
defaults:
  - override /task: paper
learning_rate: 1.0e-3
