# @package arm.targets
# A tighter target region: ±0.4 rad, >= 0.10 m apart (each run's mean distance between
# consecutive targets: the "target distance" column of paper_figures/readings.md). Defensible because
# the paper gives no region and its loaded, learning arm needs fewer steps than the spec
# region's unloaded controller alone (the-paper.md#task).
perturbation: 0.4
min_separation: 0.1
