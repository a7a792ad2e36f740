# The classical I-branch of the paper's Fig 1 A in the network's place:
#   u_I = ki * integral of the OSC's training signal dt, per adapted joint, |u_I| <= limit
# (neuroarm/adaptation/integral.py). The network keys below stay (unused) so that every
# override of them still composes; the run's name and digest say which branch ran.
defaults:
  - default
  - _self_
name: integral
integral: {}            # the gains at their declared defaults (neuroarm.adaptation.integral.PARAMS):
                        # ki chosen by +experiment=integral_gain, limit the Jaco2's peak torque
