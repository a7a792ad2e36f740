# @package _global_
# The paper also calls 5000 neurons "the size of the SNN": one ensemble of n_neurons
# instead of the reference example's five (the-paper.md#network).
adaptation:
  n_ensembles: 1
