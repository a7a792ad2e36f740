# @package _global_
# The paper states no velocity limit; the spec took 0.5 m/s. With 1.0 m/s the limit
# binds half as often, which shortens every long reach (spec §11: ~480 instead of ~840
# steps with no load).
controller:
  vmax: 1.0
