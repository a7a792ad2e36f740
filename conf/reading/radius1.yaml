# @package _global_
# nengo's default ensemble radius 1. The scaled inputs lie on the unit sphere, so radius
# 1 is what nengo itself would choose; the spec took sqrt(11), the reference library's
# value at the paper's time (the-paper.md#network).
adaptation:
  radius: 1.0
