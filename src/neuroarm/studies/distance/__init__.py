"""The distance law: steps against the distance to the previous target (``causes_rule.md``)."""
