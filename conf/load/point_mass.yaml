# A point mass at the end-effector, as MuJoCo xfrc_applied (the-paper.md#load).
defaults:
  - base_point_mass
  - _self_
name: point_mass
mass_kg: 1.0
