# @package _global_
# Fig 2: ensemble size. python reproduce/run.py -m +experiment=fig2_ensemble_size
experiment_name: fig2_ensemble_size
n_targets: 3
learning_rate: 5.0e-5
hydra:
  sweeper:
    params:
      n_neurons: 2500,5000,10000
