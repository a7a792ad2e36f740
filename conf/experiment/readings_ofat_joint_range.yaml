# @package _global_
# Readings study again under the joint_range input scaling, stage 2
# (src/neuroarm/studies/readings/readings_rescreen_rule.md): one factor at a time around the cell the
# rule chose from the joint_range screen's records alone (paper_figures/readings.md,
# "readings_screen, input map sct, scaling joint_range"): extra gravity x4, the tight
# target region. The six factors of the first study and dwell50; the cell itself is the
# screen's runs, not run again. joint_range is the arm's default scaling, so the
# fixed_scaling reading can replace it. 7 x 6 x 3 = 126 runs.
# python reproduce/run.py -m +experiment=readings_ofat_joint_range
defaults:
  - override /load: extra_gravity
  - override /geometry: tight
experiment_name: readings_ofat
profile: quick
n_targets: 3
n_neurons: 5000
task:
  train_cycles: 5
  n_test_tasks: 50
hydra:
  sweeper:
    params:
      seed: 0,1,2
      reading: kv10,vmax1,one_ensemble,radius1,fixed_scaling,threshold5cm,dwell50
      +condition: fig5a_no_learning,fig5b_frozen_test,fig5c_test_only,fig3d_lr5e-5,fig3b_lr1e-5,fig3a_lr1e-3
