# @package arm.targets
# The reference region of the causes study (src/neuroarm/studies/causes/causes_rule.md): a
# box in operational space around the start position, whose half-width makes two distinct
# targets lie the reference example's reach (|(0.2, -0.2, -0.2)| m) apart on average,
# solved from forward kinematics alone (src/neuroarm/studies/causes/reference_region.md,
# python analysis/reference_region.py). The joint perturbation only has to reach the box.
perturbation: 1.0
min_separation: 0.15
box_half_width: 0.276
