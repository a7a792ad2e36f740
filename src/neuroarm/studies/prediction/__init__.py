"""The 95% prediction interval for a new draw (``prediction_rule.md``)."""
