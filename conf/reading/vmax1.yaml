# @package _global_
# The paper states no velocity limit; the spec took 0.5 m/s. With 1.0 m/s the limit
# binds half as often, which shortens every long reach (the project's first unloaded runs:
# ~480 instead of ~840 steps).
controller:
  vmax: 1.0
