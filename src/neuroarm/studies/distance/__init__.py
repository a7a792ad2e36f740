"""The distance law: steps against the distance to the previous target (``causes_rule.md``)."""

# the modules another study may import from this one: the law's fit, read by the causes
# study (tests/test_architecture.py holds every import between studies to these)
OFFERS = ("measure",)
