# @package _global_
# The whole pipeline in seconds: python reproduce/run.py +experiment=smoke
experiment_name: smoke
n_neurons: 100
task:
  train_cycles: 1
  n_test_tasks: 5
