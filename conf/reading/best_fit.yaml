# @package _global_
# The best-fit reading, chosen by the pre-registered rule (src/neuroarm/studies/readings/readings_rule.md)
# at stage 3 of the readings study (paper_figures/readings.md, which gives its fit-set
# score at the paper's scale beside the spec reading's): gravity x4 / mid. The same choices as
# conf/reading/gravity4_mid.yaml (so the same run digests): the spec's extra gravity x4,
# targets in the mid region (±0.4 rad joint perturbation, >= 0.10 m apart). Whether it
# replaces the spec reading as the default is the hold-out's to decide
# (src/neuroarm/studies/readings/readings_holdout_rule.md).
defaults:
  - override /load: extra_gravity
  - override /geometry: mid
