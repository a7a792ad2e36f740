"""The default reading decided again on seeds no choice has seen
(``default_reading_rule.md``)."""
