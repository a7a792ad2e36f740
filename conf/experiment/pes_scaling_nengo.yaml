# @package _global_
# The PES-scaling side test's comparison runs (src/neuroarm/studies/pes_scaling/
# pes_scaling_same_code_rule.md): Fig 2's sizes with nengo's own PES (divided by the
# ensemble's size), made by the side test's code. python reproduce/run.py -m
# +experiment=pes_scaling_nengo seed=0
experiment_name: pes_scaling_nengo
n_targets: 3
learning_rate: 5.0e-5
record:
  plots: false
hydra:
  sweeper:
    params:
      n_neurons: 2500,5000
