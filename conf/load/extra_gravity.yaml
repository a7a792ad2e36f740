# u += factor * g(q): the reference example's "extra gravity" (the-paper.md#load, paper choice).
defaults:
  - base_extra_gravity
  - _self_
name: extra_gravity
factor: 4.0
