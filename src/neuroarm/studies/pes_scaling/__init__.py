"""The ensemble-size side test: PES's step divided by a fixed n_ref instead of the
ensemble's size (``pes_scaling_rule.md``)."""
