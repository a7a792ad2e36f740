# @package arm.targets
# The tightest region of the readings study: ±0.25 rad, >= 0.05 m apart (each run's mean
# distance between consecutive targets: paper_figures/readings.md, "target distance").
perturbation: 0.25
min_separation: 0.05
