# @package _global_
# Readings study, stage 3: the 3 best quick-scale readings of stages 1-2 by the
# rule (src/neuroarm/studies/readings/readings_rule.md; paper_figures/readings.md), and the spec
# reading, at the paper's scale (20 training cycles, 1000 test tasks), seed 0, at the six
# fit-set conditions (Fig 3 C, lr 1e-4, has no published number and is left out).
# 4 x 6 = 24 runs; the spec reading last, its runs are the longest.
# python reproduce/run.py -m +experiment=readings_confirm
experiment_name: readings_confirm
profile: paper
n_targets: 3
n_neurons: 5000
seed: 0
hydra:
  sweeper:
    params:
      reading: gravity3_tight,gravity4_mid,gravity4_mid_radius1,spec
      +condition: fig5a_no_learning,fig5b_frozen_test,fig5c_test_only,fig3d_lr5e-5,fig3b_lr1e-5,fig3a_lr1e-3
