# @package _global_
# Readings study, stage 2: one factor at a time around the screen's best cell.
# The cell is the one src/neuroarm/studies/readings/readings_rule.md selects from the screen's records
# (runs/readings_screen; its scores and tie-breaks: paper_figures/readings.md): extra
# gravity x4, the mid target region. Each reading changes one choice from the spec (conf/reading/); the cell itself
# is the screen's runs, not run again. 6 x 6 x 3 = 108 runs, made on the calibrate input
# scaling (then the default): rerun them with arm.input_scaling.mode=calibrate. The study
# again under joint_range: readings_ofat_joint_range.yaml.
# python reproduce/run.py -m +experiment=readings_ofat
defaults:
  - override /load: extra_gravity
  - override /geometry: mid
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
      reading: kv10,vmax1,one_ensemble,radius1,fixed_scaling,threshold5cm
      +condition: fig5a_no_learning,fig5b_frozen_test,fig5c_test_only,fig3d_lr5e-5,fig3b_lr1e-5,fig3a_lr1e-3
