"""Which part of the seeds' spread is the targets, which the network
(``src/neuroarm/data/variance_rule.md``)."""
