# A point mass at the end-effector, as MuJoCo xfrc_applied (spec §5).
defaults:
  - base_point_mass
  - _self_
name: point_mass
mass_kg: 1.0
