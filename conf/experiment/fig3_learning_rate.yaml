# @package _global_
# Fig 3: learning rate. python reproduce/run.py -m +experiment=fig3_learning_rate
# The rates in the paper's panel order (A 1e-3, B 1e-5, C 1e-4, D 5e-5): the figure's
# panels follow this list.
experiment_name: fig3_learning_rate
n_targets: 3
n_neurons: 5000
hydra:
  sweeper:
    params:
      learning_rate: 1.0e-3,1.0e-5,1.0e-4,5.0e-5
