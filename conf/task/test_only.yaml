# Fig 5 C: no training phase, the test phase only (learning on).
defaults:
  - paper
  - _self_
name: test_only
train_phase: false
