# @package _global_
# Fig 4 and Table 1: target count. python reproduce/run.py -m +experiment=fig4_target_count
experiment_name: fig4_target_count
n_neurons: 5000
learning_rate: 5.0e-5
hydra:
  sweeper:
    params:
      n_targets: range(4,10)
