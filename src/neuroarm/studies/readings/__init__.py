"""The readings study: which reading of the paper's silent choices reproduces its
claims (``src/neuroarm/data/readings_rule.md`` and its amendments), with its hold-out."""
