# u += factor * g(q): the reference example's "extra gravity" (the-paper.md#load, paper
# choice), factor 4 (neuroarm.plant.loads.ExtraGravity.PARAMS).
defaults:
  - base_extra_gravity
  - _self_
name: extra_gravity
