# @package _global_
# The screen's second cell (paper_figures/readings.md): extra gravity x3 (the paper's
# "equivalent weight of 1kg" fixes no factor) and the tight region (±0.25 rad, >= 0.05 m).
defaults:
  - override /load: extra_gravity_x3
  - override /geometry: tight
