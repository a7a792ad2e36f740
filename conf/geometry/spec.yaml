# @package arm.targets
# The spec's target region (docs/explanation/the-paper.md#task): joints 0-4 perturbed by ±0.6 rad,
# consecutive targets >= 0.15 m apart (each run's mean distance between consecutive
# targets: paper_figures/readings.md). The same values as conf/arm/jaco2.yaml.
perturbation: 0.6
min_separation: 0.15
