"""The default reading decided again on seeds no choice has seen
(``src/neuroarm/data/default_reading_rule.md``)."""
