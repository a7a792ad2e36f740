"""The input-scaling comparison, ``joint_range`` against ``calibrate``
(``src/neuroarm/data/input_scaling_rule.md``)."""
