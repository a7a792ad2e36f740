# @package _global_
# Fig 5: A no_learning, B frozen_test, C test_only, D paper (training then test).
# python reproduce/run.py -m +experiment=fig5_training_variants
experiment_name: fig5_training_variants
n_targets: 3
n_neurons: 5000
learning_rate: 5.0e-5
hydra:
  sweeper:
    params:
      task: no_learning,frozen_test,test_only,paper
