# @package _global_
# Hold-out (readings study): Table 1's 9-target row (training then test at 5e-5, 5000
# neurons): its means, CIs and p, and the ~15% test speed-up at 9 targets.
defaults:
  - override /task: paper
learning_rate: 5.0e-5
n_targets: 9
