# @package arm.targets
# The spec's target region (docs/explanation/the-paper.md#task): joints 0-4 perturbed by ±0.6 rad,
# consecutive targets >= 0.15 m apart. Mean distance between consecutive targets,
# 3 targets, seeds 0-39: 0.355 m (sd 0.122). The same values as conf/arm/jaco2.yaml.
perturbation: 0.6
min_separation: 0.15
