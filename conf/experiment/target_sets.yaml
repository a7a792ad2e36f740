# @package _global_
# The target-set study (src/neuroarm/studies/target_sets/target_sets_rule.md): 150 sets of 5 targets, one
# network seed, the best fit's load and region, 200 test tasks, 32 bits.
# python reproduce/run.py -m +experiment=target_sets   (or make target-sets)
defaults:
  - override /reading: best_fit
experiment_name: target_sets
n_targets: 5
n_neurons: 5000
learning_rate: 5.0e-5
seed: 0
adaptation:
  precision: 32
task:
  n_test_tasks: 200
hydra:
  sweeper:
    params:
      task.target_seed: range(0,150)
