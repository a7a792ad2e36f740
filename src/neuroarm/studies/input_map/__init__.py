"""The input-map comparison, ``sct`` against ``tfww`` (``src/neuroarm/data/input_map_rule.md``)."""
