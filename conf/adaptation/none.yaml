# PD only: the OSC alone, no adaptive term at all. Not the same as
# learning_rate=0, where the network still runs and adds its output (zero only because
# its decoders start at zero).
defaults:
  - default
  - _self_
name: none
