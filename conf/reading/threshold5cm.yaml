# @package _global_
# The paper does not state its reach criterion; the spec took the reference example's
# 0.02 m. 0.05 m is the looser reading: a task ends as soon as the arm is close.
task:
  threshold: 0.05
