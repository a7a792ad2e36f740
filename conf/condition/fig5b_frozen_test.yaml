# @package _global_
# Fig 5 B: 5e-5 in training, 0 in test ("every test task at 2000").
defaults:
  - override /task: frozen_test
learning_rate: 5.0e-5
