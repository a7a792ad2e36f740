# A point mass at the end-effector, as MuJoCo xfrc_applied (spec §5).
name: point_mass
mass_kg: 1.0
