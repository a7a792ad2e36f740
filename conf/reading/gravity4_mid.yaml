# @package _global_
# The readings screen's best cell (its score: paper_figures/readings.md): the spec's
# extra gravity x4, targets in the mid region (±0.4 rad, >= 0.10 m apart). Defensible:
# the paper names no target region, and the spec region's unloaded controller alone is
# slower than the paper's loaded, learning arm (the-paper.md#task).
defaults:
  - override /load: extra_gravity
  - override /geometry: mid
