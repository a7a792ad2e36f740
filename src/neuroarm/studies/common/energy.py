"""An ESTIMATE of the energy per control step, from a run's activity counts.

Two ways of computing the same adaptive term, with the per-operation energies of
``conf/analysis.yaml``'s ``energy`` section (each cited there):

- **on neuromorphic hardware** (Loihi's published energies): every neuron updates each
  step, each spike is one synaptic operation per decoded output, each PES weight update
  one synaptic update::

      E_neuro = N * E_neuron + spikes_per_step * n_output * E_synop
                + weight_updates_per_step * E_update

- **as dense float32 arithmetic** on a CPU-class core: per step the encoders
  (N * d multiply-accumulates), the decoders (N * n_output), the LIF voltage and PES
  pre-synapse filters (2 per neuron) and one MAC per PES weight update, each MAC with
  one operand loaded from cache::

      MACs     = N * (d + n_output + 2) + weight_updates_per_step
      E_dense  = MACs * (E_mac + E_load)

  The classical integral term is one MAC per joint per step (``n_output``); PD only
  adds nothing to the PD controller both share.

Both leave out what they share or what no constant covers: the OSC, moving the input
onto the chip, leakage and idle power. An estimate from counts, not a measurement.
Values are [uJ] per step of 1 ms, i.e. the average power in [mW].
"""

from __future__ import annotations

from dataclasses import dataclass

PJ_PER_UJ = 1e6
ALLOWED = "a number >= 0 [pJ]"  # every constant


@dataclass
class EnergyConstants:
    """Per-operation energies [pJ] (``conf/analysis.yaml``, ``energy``)."""

    synaptic_op_pj: float
    synaptic_update_pj: float
    neuron_update_pj: float
    mac_pj: float
    operand_load_pj: float

    def __post_init__(self) -> None:
        for name, value in vars(self).items():
            if not (isinstance(value, int | float) and value >= 0 and value == value):
                raise ValueError(f"energy.{name}={value} is not allowed: {ALLOWED}")


def neuromorphic_uj_per_step(
    neurons: int,
    n_output: int,
    spikes_per_step: float,
    weight_updates_per_step: float,
    constants: EnergyConstants,
) -> float:
    """E_neuro of the module docstring [uJ per step]."""
    c = constants
    picojoules = (
        neurons * c.neuron_update_pj
        + spikes_per_step * n_output * c.synaptic_op_pj
        + weight_updates_per_step * c.synaptic_update_pj
    )
    return picojoules / PJ_PER_UJ


def dense_macs_per_step(
    neurons: int, dimensions: int, n_output: int, weight_updates_per_step: float
) -> float:
    """MACs of the module docstring: the network's step as dense arithmetic."""
    return neurons * (dimensions + n_output + 2) + weight_updates_per_step


def dense_uj_per_step(macs: float, constants: EnergyConstants) -> float:
    """E_dense of the module docstring [uJ per step]."""
    return macs * (constants.mac_pj + constants.operand_load_pj) / PJ_PER_UJ
