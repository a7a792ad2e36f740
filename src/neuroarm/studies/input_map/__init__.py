"""The input-map comparison, ``sct`` against ``tfww`` (``input_map_rule.md``)."""
