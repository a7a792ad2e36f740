# @package _global_
# The PES-scaling side test (src/neuroarm/studies/pes_scaling/pes_scaling_rule.md): PES's
# step divided by 5000 whatever the ensemble's size, a hypothesis test of Fig 2's claim,
# never the paper's method. python reproduce/run.py -m +experiment=pes_scaling seed=0
experiment_name: pes_scaling
n_targets: 3
learning_rate: 5.0e-5
adaptation:
  pes_reference_neurons: 5000
record:
  plots: false
hydra:
  sweeper:
    params:
      n_neurons: 2500,5000,10000
