# @package _global_
# The joint_range screen's second cell (paper_figures/readings.md, "readings_screen,
# input map sct, scaling joint_range"): extra gravity x2 and the mid region (±0.4 rad,
# >= 0.10 m).
defaults:
  - override /load: extra_gravity_x2
  - override /geometry: mid
