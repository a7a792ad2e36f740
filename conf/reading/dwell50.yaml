# @package _global_
# The reference's random-target example counts a reach only after 50 consecutive steps
# within the threshold; the spec counted the first step inside
# (src/neuroarm/studies/readings/readings_rescreen_rule.md).
task:
  dwell_steps: 50
