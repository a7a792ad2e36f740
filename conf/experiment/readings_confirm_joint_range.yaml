# @package _global_
# Readings study again under the joint_range input scaling, stage 3
# (src/neuroarm/studies/readings/readings_rescreen_rule.md): the 3 best quick-scale readings of
# stages 1-2 of the joint_range study by the rule's score and tie-break
# (paper_figures/readings.md: gravity x4 / tight 5 claims, gravity x2 / mid 4 with
# tie-break 0.419, gravity x4 / mid 4 with 0.648; every stage-2 reading ranks below
# them) and the spec reading, all under joint_range (the arm's default scaling), at the
# paper's scale, seed 0, at the six fit-set conditions. 4 x 6 = 24 runs; the spec
# reading last, its runs are the longest.
# python reproduce/run.py -m +experiment=readings_confirm_joint_range
experiment_name: readings_confirm
profile: paper
n_targets: 3
n_neurons: 5000
seed: 0
hydra:
  sweeper:
    params:
      reading: gravity4_tight,gravity2_mid,gravity4_mid,spec
      +condition: fig5a_no_learning,fig5b_frozen_test,fig5c_test_only,fig3d_lr5e-5,fig3b_lr1e-5,fig3a_lr1e-3
