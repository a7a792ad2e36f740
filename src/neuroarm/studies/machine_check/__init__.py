"""The machines' part in the pre-training comparison
(``machine_check_rule.md``)."""
