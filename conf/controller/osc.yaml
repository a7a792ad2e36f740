# Operational space control (the-paper.md#osc). Its gains are declared with the OSC
# (neuroarm.control.osc.PARAMS: the paper's Kp = 200 and Kd = 10, the latter read as the
# null-space damping null_kd; the other reading is `controller.kv=10`); every key, its
# default and its rule: docs/reference/configuration.md.
defaults:
  - base_controller
  - _self_
