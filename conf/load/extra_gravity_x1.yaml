# Extra gravity u += 1 * g(q): a weaker load than the reference example's x4, for the
# readings study (the paper's "equivalent weight of 1kg" does not fix the factor).
defaults:
  - extra_gravity
  - _self_
factor: 1.0
