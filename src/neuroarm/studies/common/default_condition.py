"""The default condition each study's rule varies one key of: the declared defaults of
the keys the paper varies (:mod:`neuroarm.adaptation.network_params`,
:mod:`neuroarm.task.schedule`), so a study reads them from their one declaration."""

from neuroarm.adaptation.network_params import PARAMS as NETWORK
from neuroarm.task.schedule import PARAMS as SCHEDULE

N_NEURONS: int = NETWORK["n_neurons"].default
LEARNING_RATE: float = NETWORK["learning_rate"].default
N_TARGETS: int = SCHEDULE["n_targets"].default
DEFAULT = {"n_neurons": N_NEURONS, "learning_rate": LEARNING_RATE, "n_targets": N_TARGETS}
