# @package _global_
# The joint_range screen's best cell (paper_figures/readings.md, "readings_screen, input
# map sct, scaling joint_range"): the spec's extra gravity x4 and the tight region
# (±0.25 rad, >= 0.05 m).
defaults:
  - override /load: extra_gravity
  - override /geometry: tight
