# DeWolf et al. 2016 dynamics adaptation (the-paper.md#network): the paper's spiking
# network, every parameter at its declared default (neuroarm.adaptation.dynamics.PARAMS,
# the intercept triangle's in neuroarm.adaptation.network; docs/reference/configuration.md).
# n_neurons and learning_rate are top-level keys.
defaults:
  - base_adaptation
  - _self_
