# The classical I-branch of the paper's Fig 1 A in the network's place:
#   u_I = ki * integral of the OSC's training signal dt, per adapted joint, |u_I| <= limit
# (neuroarm/adaptation/integral.py). The network keys below stay (unused) so that every
# override of them still composes; the run's name and digest say which branch ran.
defaults:
  - default
  - _self_
name: integral
integral:
  ki: 20.0              # 1/s: u_I grows by ki * u_train per second; chosen by
                        # +experiment=integral_gain (quick scale, seed 0; rule in that file)
  limit: 30.5           # N m per joint: anti-wind-up clamp, the Jaco2's largest peak torque
