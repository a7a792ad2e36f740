# Fig 5 B: learn in training, learning rate 0 in the test phase.
defaults:
  - paper
  - _self_
name: frozen_test
test_learning_rate: 0.0
