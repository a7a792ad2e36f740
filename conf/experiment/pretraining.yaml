# @package _global_
# The pre-training study (src/neuroarm/studies/pretraining/pretraining_rule.md): five strategies
# (conf/strategy/) x seeds 0-9 at the default condition, the best fit, 32 bits.
# python reproduce/run.py -m +experiment=pretraining   (or make pretraining)
defaults:
  - override /reading: best_fit
experiment_name: pretraining
# n_targets: config.yaml's 3. Not set here: Hydra's sweeper composes +strategy before
# +experiment, so a value here would override the wider strategy's 6 targets.
n_neurons: 5000
learning_rate: 5.0e-5
adaptation:
  precision: 32
hydra:
  sweeper:
    params:
      +strategy: cyclic,random,double,none,wider
      seed: range(0,10)
