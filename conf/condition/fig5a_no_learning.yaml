# @package _global_
# Fig 5 A: learning rate 0 throughout ("every task at 2000"); as fig5_training_variants.
defaults:
  - override /task: no_learning
learning_rate: 5.0e-5
