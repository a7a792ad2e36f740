# @package arm.targets
# The tightest region of the readings study: ±0.25 rad, >= 0.05 m apart. Mean distance
# between consecutive targets, 3 targets, seeds 0-39: 0.174 m (sd 0.079), about half
# the spec region's.
perturbation: 0.25
min_separation: 0.05
