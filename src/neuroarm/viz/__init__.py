"""Pictures: the paper's figures, per-run plots, rollout video."""
