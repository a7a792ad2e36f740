# @package _global_
# The best one-factor change around the screen's cell (score 4 of 9, tie-break 0.125, the
# closest fit-set means of any reading; it diverges at lr 1e-3): gravity x4, mid region,
# and nengo's default radius 1 for the unit-sphere input.
defaults:
  - override /load: extra_gravity
  - override /geometry: mid
adaptation:
  radius: 1.0
