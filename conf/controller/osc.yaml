# Operational space control (the-paper.md#osc). The paper's "Kd = 10" is read as the
# null-space damping gain (null_kd); the other reading is `controller.kv=10`.
defaults:
  - base_controller
  - _self_
kp: 200.0        # 1/s^2
kv: null         # 1/s; null -> sqrt(2 kp) = 20
vmax: 0.5        # m/s
null_kd: 10.0    # 1/s
