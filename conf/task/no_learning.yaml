# Fig 5 A: learning rate 0 throughout.
defaults:
  - paper
  - _self_
name: no_learning
train_learning_rate: 0.0
test_learning_rate: 0.0
