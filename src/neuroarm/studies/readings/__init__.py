"""The readings study: which reading of the paper's silent choices reproduces its
claims (``readings_rule.md`` and its amendments), with its hold-out."""

# the modules another study may import from this one: the hold-out's numbers, read by the
# causes and default-reading studies (tests/test_architecture.py holds every import between
# studies to these)
OFFERS = ("holdout",)
