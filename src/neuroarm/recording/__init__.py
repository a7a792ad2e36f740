"""A run of the protocol: built from its config, executed, recorded on disk."""
