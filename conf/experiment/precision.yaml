# @package _global_
# Is 32 bits the same science as 64? The default run's conditions at quick
# scale (5 training cycles, 50 test tasks), 3 seeds, at both precisions:
#   python reproduce/run.py -m +experiment=precision results_root=runs
# make figures compares their reach rates and time-to-target distributions (precision.md).
experiment_name: precision
profile: quick
task:
  train_cycles: 5
  n_test_tasks: 50
hydra:
  sweeper:
    params:
      adaptation.precision: 64,32
      seed: 0,1,2
