# @package _global_
# The best one-factor change around the screen's cell (stage 2 of the readings study; its
# score, tie-break and divergences: paper_figures/readings.md): gravity x4, mid region,
# and nengo's default radius 1 for the unit-sphere input.
defaults:
  - override /load: extra_gravity
  - override /geometry: mid
adaptation:
  radius: 1.0
