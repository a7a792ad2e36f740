# @package _global_
# Readings study, the hold-out: never used to choose a reading, run only to
# decide whether the chosen one may become the default (rule:
# src/neuroarm/studies/readings/readings_holdout_rule.md, committed before these runs). Fig 2's
# 2500 neurons and Table 1's 5 and 9 targets (the two ends of the ~15% speed-up claim's
# set 5, 6, 9 that are also Table 1 rows), at the paper's scale, seed 0, under stage 3's
# best non-spec reading (gravity x4 / mid) and the spec reading. The 5000-neuron,
# 3-target run each needs is stage 3's fig3d_lr5e-5 run of the same reading.
# 2 x 3 = 6 runs. python reproduce/run.py -m +experiment=readings_holdout
experiment_name: readings_holdout
profile: paper
seed: 0
hydra:
  sweeper:
    params:
      reading: gravity4_mid,spec
      +condition: fig2_n2500,table1_t5,table1_t9
