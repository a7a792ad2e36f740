"""The spiking network's parameters a run's config sets, each declared once (DeWolf et
al. 2016's dynamics adaptation; the-paper.md#network): :class:`DynamicsAdaptation`
defaults to them and checks its arguments with their rules, and the config schema makes
``n_neurons``, ``learning_rate`` and ``adaptation.*`` from them.
"""

from __future__ import annotations

from neuroarm.adaptation.precision import PRECISIONS
from neuroarm.checks import Param, integer_at_least, number_above, number_at_least, one_of, optional

BACKENDS = ("nengo", "fused")
SECONDS = "seconds"
# the network's parameters a run's config sets (DeWolf et al. 2016; the-paper.md#network)
PARAMS = {
    "n_neurons": Param(5000, integer_at_least(1), "neurons per ensemble: the paper's "
                       "\"ensemble size\" (Fig 2: 2500, 5000, 10000)"),
    "n_ensembles": Param(5, integer_at_least(1), "ensembles, each seeing the whole input "
                         "(the reference example's 5; 1 is the \"one SNN of 5000\" reading)"),
    "learning_rate": Param(5e-5, number_at_least(0), "PES learning rate (Fig 3: 1e-3, 1e-4, "
                           "5e-5, 1e-5); nengo divides its step by n_neurons"),
    "pes_reference_neurons": Param(None, optional(integer_at_least(1), "nengo's rule, divided "
                                   "by n_neurons"), "n_ref: divide the PES step by n_ref, not "
                                   "n_neurons (a hypothesis test of the ensemble-size claim, "
                                   "src/neuroarm/studies/pes_scaling/; never the paper's method)"),
    "radius": Param(None, optional(number_above(0), "sqrt of the dimensions"),
                    "ensemble radius; null: sqrt(n_input + 1), sqrt(11) for the Jaco2"),
    "tau_input": Param(0.012, number_above(0, SECONDS), "lowpass of the input [s]"),
    "tau_output": Param(0.2, number_above(0, SECONDS), "lowpass of the output [s]"),
    "tau_training": Param(0.012, number_above(0, SECONDS), "lowpass of the training signal [s]"),
    "pes_pre_synapse": Param(0.005, number_above(0, SECONDS),
                             "lowpass of the PES rule's presynaptic activity [s]"),
    "tau_rc": Param(0.02, number_above(0, SECONDS), "LIF membrane time constant [s]"),
    "tau_ref": Param(0.002, number_at_least(0, SECONDS), "LIF refractory period [s]"),
    "backend": Param("fused", one_of(BACKENDS), "the simulator: fused (one compiled kernel, "
                     "tested equal to nengo) or nengo (the reference simulator)"),
    "precision": Param(64, one_of(PRECISIONS), "bits of the network's floats, 64 or 32 "
                       "(nengo's precision setting; both backends)"),
}  # fmt: skip
