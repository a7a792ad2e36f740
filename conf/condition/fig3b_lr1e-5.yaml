# @package _global_
# Fig 3 B: learning rate 1e-5 throughout ("not completed, peak at 2000").
defaults:
  - override /task: paper
learning_rate: 1.0e-5
