"""The input-scaling comparison, ``joint_range`` against ``calibrate``
(``input_scaling_rule.md``)."""

# the modules another study may import from this one: a record's input saturation, read by
# the paper's study (tests/test_architecture.py holds every import between studies to these)
OFFERS = ("measure",)
