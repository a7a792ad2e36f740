"""Configs: typed schemas, the rules beyond types, the run digest, the sweep check."""
