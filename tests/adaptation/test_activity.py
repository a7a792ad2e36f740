"""The network's activity counts: equal across backends, as defined, and stored per task."""

import math

import numpy as np
import pytest
from stand_ins import inputs, twins

from neuroarm.adaptation.activity import COLUMNS, Activity
from neuroarm.studies.common.energy import (
    EnergyConstants,
    dense_macs_per_step,
    dense_uj_per_step,
    neuromorphic_uj_per_step,
)


def test_identical_spike_trains_give_identical_counts_on_both_backends():
    reference, fused = twins(learning_rate=1e-4)
    for step, (x, training) in enumerate(inputs(300)):
        if step == 150:  # a frozen phase: no weight updates from here
            reference.set_learning_rate(0.0)
            fused.set_learning_rate(0.0)
        reference.step(x, training)
        fused.step(x, training)
        for a, b in zip(reference.simulator.spikes, fused.simulator.spikes, strict=True):
            np.testing.assert_array_equal(a != 0, b != 0)
    counted_ref, counted_fused = reference.activity(), fused.activity()
    np.testing.assert_array_equal(counted_ref.spikes_per_neuron, counted_fused.spikes_per_neuron)
    assert counted_ref.spikes_per_neuron.sum() > 0, "the network spiked"
    assert counted_ref.columns() == counted_fused.columns()
    assert counted_ref.weight_updates == 150 * 3 * 120 * 5, "N x n_output per learning step"


def test_reset_starts_the_count_over():
    _, fused = twins()
    steps = list(inputs(50))
    for x, training in steps:
        fused.step(x, training)
    fused.reset_activity()
    assert fused.activity().steps == 0
    assert fused.activity().spikes_per_neuron.sum() == 0
    fused.step(*steps[0])
    assert fused.activity().steps == 1


def test_the_columns_follow_their_definitions():
    spikes = np.array([0, 0, 4, 6])  # 10 spikes, 2 silent neurons
    columns = Activity(steps=5, spikes_per_neuron=spikes, weight_updates=40, n_output=3, dt=0.001)
    got = columns.columns()
    assert set(got) == set(COLUMNS)
    assert got["spikes_per_step"] == 2.0
    assert got["rate_hz"] == pytest.approx(10 / (4 * 5 * 0.001))
    assert got["silent_fraction"] == 0.5
    assert got["weight_updates_per_step"] == 8.0
    assert got["synaptic_events_per_step"] == 2.0 * 3 + 8.0
    empty = Activity(0, spikes, 0, 3, 0.001).columns()
    assert all(math.isnan(v) for v in empty.values())


CONSTANTS = EnergyConstants(
    synaptic_op_pj=23.6, synaptic_update_pj=120.0, neuron_update_pj=81.0, mac_pj=4.6,
    operand_load_pj=5.0,
)  # fmt: skip


def test_the_energy_estimate_is_its_formula():
    # 25000 neurons, 6 outputs, 400 spikes and 150000 weight updates per step
    neuro = neuromorphic_uj_per_step(25000, 6, 400.0, 150000.0, CONSTANTS)
    assert neuro == pytest.approx((25000 * 81.0 + 400 * 6 * 23.6 + 150000 * 120.0) * 1e-6)
    macs = dense_macs_per_step(25000, 13, 6, 150000.0)
    assert macs == 25000 * (13 + 6 + 2) + 150000
    assert dense_uj_per_step(macs, CONSTANTS) == pytest.approx(macs * 9.6e-6)


def test_a_bad_energy_constant_is_one_clear_error():
    with pytest.raises(ValueError, match=r"energy.mac_pj=-1.0 is not allowed"):
        EnergyConstants(23.6, 120.0, 81.0, -1.0, 5.0)
