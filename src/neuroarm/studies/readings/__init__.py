"""The readings study: which reading of the paper's silent choices reproduces its
claims (``readings_rule.md`` and its amendments), with its hold-out."""
