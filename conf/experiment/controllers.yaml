# @package _global_
# What the spiking network buys: PD only, PD + integral term, PD + SNN, under
# the extra-gravity load, the same targets and seeds, under both readings:
#   python reproduce/run.py -m +experiment=controllers seed=0                  # paper scale
#   python reproduce/run.py -m +experiment=controllers seed=0,1,2 profile=quick \
#       task.train_cycles=5 task.n_test_tasks=50                               # quick scale
# make figures writes paper_figures/controllers.{md,csv,png} from these runs.
experiment_name: controllers
n_targets: 3
n_neurons: 5000
# the SNN runs again here rather than reusing an earlier record of the same config:
# records made before the activity counts existed lack what the energy estimate needs
reuse: false
hydra:
  sweeper:
    params:
      reading: spec,best_fit
      adaptation: none,integral,default
