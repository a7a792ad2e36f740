"""Why the numbers differ: the pre-registered study of the causes (``causes_rule.md``),
its reference target region (:mod:`.reference_region`) and its report."""
