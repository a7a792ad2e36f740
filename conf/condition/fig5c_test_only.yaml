# @package _global_
# Fig 5 C: no training phase, the test phase at 5e-5 (its published numbers: src/neuroarm/data/published.yaml).
defaults:
  - override /task: test_only
learning_rate: 5.0e-5
