"""The pre-training comparison (``pretraining_rule.md``)."""

# the modules another study may import from this one: its outcomes, read by the target-sets
# study's block (tests/test_architecture.py holds every import between studies to these)
OFFERS = ("measure",)
