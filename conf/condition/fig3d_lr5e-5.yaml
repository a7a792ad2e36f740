# @package _global_
# Fig 3 D and Fig 5 D: learning rate 5e-5, training then test ("under 1000 steps";
# training 560.63, test 650.85, t-test p = 0.011).
defaults:
  - override /task: paper
learning_rate: 5.0e-5
