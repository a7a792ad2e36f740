# @package arm.targets
# A tighter target region: ±0.4 rad, >= 0.10 m apart. Mean distance between
# consecutive targets, 3 targets, seeds 0-39: 0.275 m (sd 0.111). Defensible because
# the paper gives no region and its loaded, learning arm needs 560-750 steps, which the
# spec region's unloaded controller alone does not reach (~840 steps in the project's first
# unloaded runs).
perturbation: 0.4
min_separation: 0.1
