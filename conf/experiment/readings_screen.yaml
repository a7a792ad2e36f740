# @package _global_
# Readings study, stage 1: the two strongest factors crossed, load x target
# geometry, each cell at the six conditions of the fit set (conf/condition/), 3 seeds,
# quick scale (5 training cycles, 50 test tasks). Seeds are the outermost loop, so an
# interrupted screen has whole seeds. 3 x 5 x 3 x 6 = 270 runs. The first study ran on the
# calibrate input scaling (add arm.input_scaling.mode=calibrate to rerun it); this file as
# it stands makes the study again on the default, joint_range (readings_rescreen_rule.md).
# python reproduce/run.py -m +experiment=readings_screen
experiment_name: readings_screen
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
      load: extra_gravity_x1,extra_gravity_x2,extra_gravity_x3,extra_gravity,point_mass
      geometry: spec,mid,tight
      +condition: fig5a_no_learning,fig5b_frozen_test,fig5c_test_only,fig3d_lr5e-5,fig3b_lr1e-5,fig3a_lr1e-3
