"""The pre-training comparison (``src/neuroarm/data/pretraining_rule.md``)."""
