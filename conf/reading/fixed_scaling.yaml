# @package _global_
# The reference example's fixed input scaling instead of the spec's calibration
# (the values below; they do not fit this start pose: joint 0 sits 23 scaled units off, so its
# input is clipped; the-paper.md#network).
arm:
  input_scaling:
    mode: fixed
    means: [0.12, 2.14, 1.87, 4.32, 0.59, 0.12, -0.38, -0.42, -0.29, 0.36]
    variances: [0.08, 0.6, 0.7, 0.3, 0.6, 0.08, 1.4, 1.6, 0.7, 1.2]
