"""The 95% prediction interval for a new draw (``src/neuroarm/data/prediction_rule.md``)."""
