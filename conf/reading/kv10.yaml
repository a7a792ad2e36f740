# @package _global_
# The literal reading of the paper's "Kd = 10": the OSC's own velocity gain is 10
# instead of sqrt(2 kp) = 20 (the spec reads Kd as the null-space damping; the-paper.md#osc).
controller:
  kv: 10.0
