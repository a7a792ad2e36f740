"""The machines' part in the pre-training comparison
(``src/neuroarm/data/machine_check_rule.md``)."""
