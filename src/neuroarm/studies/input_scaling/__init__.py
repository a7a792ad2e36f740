"""The input-scaling comparison, ``joint_range`` against ``calibrate``
(``input_scaling_rule.md``)."""
