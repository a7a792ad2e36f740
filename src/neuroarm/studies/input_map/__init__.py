"""The input-map comparison, ``sct`` against ``tfww`` (``input_map_rule.md``)."""

# the modules another study may import from this one: its judgement and how it is shown,
# reused by the input-scaling study (tests/test_architecture.py holds every import between
# studies to these)
OFFERS = ("measure", "report")
