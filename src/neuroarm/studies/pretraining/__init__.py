"""The pre-training comparison (``pretraining_rule.md``)."""
