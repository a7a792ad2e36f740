"""Pictures: the paper's figures, per-run plots, rollout video.

Importing this package selects matplotlib's non-interactive Agg backend, once, for
every plotting module below it (figures are written to files, never shown).
"""

import matplotlib

matplotlib.use("Agg")
