"""The target-set study: which features of a target set make it learn faster
(``target_sets_rule.md``), and the README's follow-on block."""
