# @package _global_
# Hold-out (readings study): Fig 2's 2500-neuron ensembles, training then test at 5e-5,
# 3 targets. Beside fig3d_lr5e-5 (5000 neurons) it gives "2500 neurons complete 10-15%
# fewer tasks than 5000".
defaults:
  - override /task: paper
learning_rate: 5.0e-5
n_neurons: 2500
