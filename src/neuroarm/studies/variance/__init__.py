"""Which part of the seeds' spread is the targets, which the network
(``variance_rule.md``)."""
