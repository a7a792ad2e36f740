"""Why the numbers differ: the pre-registered study of the causes (``causes_rule.md``),
its reference target region (:mod:`.reference_region`) and its report."""

# the modules another study may import from this one: each number's measured cause and
# the words for it, read by the paper's study (tests/test_architecture.py holds every
# import between studies to these)
OFFERS = ("claims", "measure", "words")
