"""The ensemble-size side test: PES's step divided by a fixed n_ref instead of the
ensemble's size (``pes_scaling_rule.md``)."""

# the modules another study may import from this one: the side test's numbers, read by the
# causes study (tests/test_architecture.py holds every import between studies to these)
OFFERS = ("measure",)
