# @package _global_
# Fig 3's learning rates and Fig 5 A (lr 0 throughout) under both load models:
# python reproduce/run.py -m +experiment=load_sensitivity
experiment_name: load_sensitivity
n_targets: 3
n_neurons: 5000
hydra:
  sweeper:
    params:
      load: extra_gravity,point_mass
      learning_rate: 1.0e-3,1.0e-4,5.0e-5,1.0e-5,0.0
