# @package _global_
# Fig 3 D and Fig 5 D: learning rate 5e-5, training then test ("under 1000 steps"; the
# published means and p: src/neuroarm/data/published.yaml).
defaults:
  - override /task: paper
learning_rate: 5.0e-5
