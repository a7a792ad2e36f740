# @package _global_
# The integral term's gain ki, chosen by a rule fixed before these runs:
#   the ki with the highest reach rate over all tasks, ties broken by the lower mean
#   steps over all tasks; quick scale (5 training cycles, 50 test tasks), seed 0, the
#   default (best-fit) reading. Seeds 1 and 2 and the spec reading never choose.
#   python reproduce/run.py -m +experiment=integral_gain results_root=runs
# The chosen ki is conf/adaptation/integral.yaml's; the README gives the sweep's numbers.
defaults:
  - override /adaptation: integral
experiment_name: integral_gain
profile: quick
task:
  train_cycles: 5
  n_test_tasks: 50
seed: 0
hydra:
  sweeper:
    params:
      adaptation.integral.ki: 0.2,0.5,1.0,2.0,5.0,10.0,20.0,50.0
