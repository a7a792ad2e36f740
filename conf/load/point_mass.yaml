# A point mass at the end-effector, as MuJoCo xfrc_applied (the-paper.md#load), 1 kg
# (neuroarm.plant.loads.PointMass.PARAMS).
defaults:
  - base_point_mass
  - _self_
name: point_mass
