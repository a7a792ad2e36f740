"""The float32 path: the fused kernel at 32 bits against nengo's simulator at 32 bits."""

import nengo
import numpy as np
import pytest
from stand_ins import inputs, twins
from synthetic import task_table

from neuroarm.adaptation.precision import nengo_precision
from neuroarm.config.digest import config_digest


@pytest.mark.parametrize(
    ("seed", "n_neurons", "learning_rate"), [(0, 120, 5e-5), (1, 200, 1e-3), (2, 50, 1e-4)]
)
def test_32_bit_fused_equals_nengo_at_32_bits(seed, n_neurons, learning_rate):
    """Same spike trains over 3000 steps (a frozen phase from step 1500, learning again
    from 2500); the same weights bit for bit except those below 1e-25, where the fused
    kernel's flush of pre-synaptic activities below 1e-20 (fused.PRE_TINY) leaves 0 for
    nengo's ~1e-30; outputs to float32 rounding: nengo sums J = enc @ x and W @ s with
    BLAS in another order (see fused_kernel.py's docstring).

    At 32 bits that order can decide a spike: a voltage that lands on the threshold in
    one sum and a float32 step above it in the other (seen here at step 1080 of seed 1
    on an AVX2 machine, whose OpenBLAS kernels add in another order than an AVX512
    one's). Such a tie ends the comparison: the trajectories then differ by a spike.
    It must be a tie (the silent side's voltage within 4 float32 steps of 1), and come
    after at least 1000 identical steps; a wrong kernel fails far from the threshold.
    """
    reference, fused = twins(
        precision=32, seed=seed, n_neurons=n_neurons, learning_rate=learning_rate
    )
    assert fused.simulator.enc.dtype == np.float32
    assert reference.simulator.voltages[0].dtype == np.float32
    tie = 4 * np.finfo(np.float32).eps
    worst, compared = 0.0, 0
    for step, (x, training) in enumerate(inputs(3000, seed=seed)):
        if step in (1500, 2500):
            rate = 0.0 if step == 1500 else learning_rate
            reference.set_learning_rate(rate)
            fused.set_learning_rate(rate)
        expected, got = reference.step(x, training), fused.step(x, training)
        pairs = zip(reference.simulator.spikes, fused.simulator.spikes, strict=True)
        differ = [np.flatnonzero((a != 0) != (b != 0)) for a, b in pairs]
        if any(len(d) for d in differ):
            for e, neurons in enumerate(differ):
                # the side that did not spike kept its voltage: just below the threshold
                silent = np.where(
                    reference.simulator.spikes[e][neurons] != 0,
                    fused.simulator.voltages[e][neurons],
                    reference.simulator.voltages[e][neurons],
                )
                assert np.all(np.abs(1 - silent) <= tie), f"step {step}: not a threshold tie"
            assert step >= 1000, f"a tie at step {step}, before 1000 identical steps"
            break
        compared += 1
        scale = max(1.0, float(np.abs(expected).max()))
        worst = max(worst, float(np.abs(expected - got).max()) / scale)
    assert worst < 1e-5, f"outputs differ by {worst:.2e} of their scale"
    for a, b in zip(reference.weights, fused.weights, strict=True):
        same = np.abs(a) >= 1e-25
        np.testing.assert_array_equal(a[same], b[same])
        np.testing.assert_allclose(a[~same], b[~same], rtol=0, atol=1e-25)
        assert same.mean() > 0.5, "most weights are compared bit for bit"
    assert reference.activity().spikes_per_neuron.sum() > 1000
    assert compared >= 1000


def test_building_at_32_bits_leaves_nengo_at_64():
    twins(precision=32)
    assert nengo.rc.float_dtype == np.float64
    with pytest.raises(ValueError, match="precision: 16 is not allowed"), nengo_precision(16):
        pass
    assert nengo.rc.float_dtype == np.float64


def test_precision_is_part_of_the_run_and_its_name(compose_config):
    default, single = compose_config(), compose_config("adaptation.precision=32")
    assert config_digest(default) != config_digest(single)
    assert "_f32_" in single.run_name and "_f32_" not in default.run_name


def test_the_equivalence_report_of_identical_runs_finds_no_difference():
    import pandas as pd

    from neuroarm.studies.precision.measure import equivalence

    rng = np.random.default_rng(0)
    tasks = {
        s: pd.DataFrame(
            {
                "phase": ["train"] * 15 + ["test"] * 50,
                "steps": rng.integers(200, 2001, 65),
                "reached": rng.random(65) < 0.8,
            }
        )
        for s in (0, 1)
    }
    table = equivalence({64: tasks, 32: dict(tasks)}, n_resamples=200, seed=0).set_index("phase")
    assert (table["32 - 64 [steps]"] == 0).all() and (table["KS p"] == 1.0).all()
    assert table.loc["all", "tasks with equal steps"] == 130
    shifted = {s: t.assign(steps=t.steps + 300) for s, t in tasks.items()}
    moved = equivalence({64: tasks, 32: shifted}, n_resamples=200, seed=0).set_index("phase")
    assert moved.loc["all", "32 - 64 [steps]"] == 300 and moved.loc["all", "KS p"] < 0.05


def test_the_precision_report_has_both_scales(tmp_path):
    import json
    from types import SimpleNamespace

    import pandas as pd

    from neuroarm.studies.precision import measure as precision
    from neuroarm.studies.precision import report

    def record(experiment, bits, seed, steps):
        run_dir = tmp_path / "runs" / experiment / f"b{bits}s{seed}"
        run_dir.mkdir(parents=True)
        tasks = task_table(steps[:5], steps[5:])
        tasks.to_parquet(run_dir / "tasks.parquet")
        (run_dir / "metadata.json").write_text(json.dumps({"status": "complete", "seed": seed}))
        (run_dir / "config.yaml").write_text(f"seed: {seed}\nadaptation: {{precision: {bits}}}\n")

    steps = list(range(300, 2100, 90))
    for bits in (64, 32):
        for seed in (0, 1):
            record(precision.EXPERIMENT, bits, seed, steps)
        record(precision.PAPER_SCALE, bits, 0, steps if bits == 64 else steps[::-1])
    settings = SimpleNamespace(
        results_root=tmp_path / "runs", n_resamples=200, seed=0, paper_readings={}
    )
    written = report.write(settings, tmp_path / "out")
    text = (tmp_path / "out" / "precision.md").read_text()
    assert "### At the paper's scale (the default run, seed 0)\n" in text
    table = pd.read_csv(tmp_path / "out" / "precision.csv")
    assert set(table.scale) == {"quick", "paper"} and len(written) == 2
    quick_all = table[(table.scale == "quick") & (table.phase == "all")].iloc[0]
    assert quick_all["32 - 64 [steps]"] == 0 and quick_all["tasks with equal steps"] == 40


def test_records_of_two_inputs_are_never_paired(compose_config, tmp_path):
    """A 64-bit run under one input scaling and a 32-bit run under the other share a seed
    but not a reading: nothing is compared; with both precisions under each, two
    sections, the default reading's first."""
    import json
    from types import SimpleNamespace

    import pandas as pd
    from omegaconf import OmegaConf

    from neuroarm.studies.precision import measure as precision
    from neuroarm.studies.precision import report

    def record(scaling, bits):
        cfg = compose_config(f"arm.input_scaling.mode={scaling}", f"adaptation.precision={bits}")
        run_dir = tmp_path / "runs" / precision.EXPERIMENT / f"{scaling}{bits}"
        run_dir.mkdir(parents=True)
        steps = [min(s, 2000) for s in range(300, 2100, 90)]
        tasks = task_table(steps[:5], steps[5:])
        tasks.to_parquet(run_dir / "tasks.parquet")
        (run_dir / "metadata.json").write_text(json.dumps({"status": "complete", "seed": 0}))
        (run_dir / "config.yaml").write_text(OmegaConf.to_yaml(cfg))

    record("joint_range", 64)
    record("calibrate", 32)
    found = precision.runs_by_precision(tmp_path / "runs")
    assert {name: sorted(runs) for name, runs in found.items()} == {
        "gravity x4 / mid": [64], "gravity x4 / mid / scaling calibrate": [32],
    }  # fmt: skip
    readings = {"best_fit": "gravity x4 / mid"}
    settings = SimpleNamespace(results_root=tmp_path / "runs", n_resamples=200, seed=0,
                               paper_readings=readings)  # fmt: skip
    report.write(settings, tmp_path / "out")
    assert "Not run yet" in (tmp_path / "out" / "precision.md").read_text()
    record("joint_range", 32)
    record("calibrate", 64)
    report.write(settings, tmp_path / "out")
    text = (tmp_path / "out" / "precision.md").read_text()
    default = text.index("## gravity x4 / mid / map sct (the default reading)")
    assert default < text.index("## gravity x4 / mid / scaling calibrate / map sct")
    table = pd.read_csv(tmp_path / "out" / "precision.csv")
    assert set(table.reading) == {"gravity x4 / mid", "gravity x4 / mid / scaling calibrate"}


def test_the_paper_scale_heading_names_the_seeds_both_precisions_have():
    from neuroarm.studies.precision.report import paper_scale_heading

    three = {64: dict.fromkeys((0, 1, 2)), 32: dict.fromkeys((0, 1, 2))}
    assert paper_scale_heading(three) == "### At the paper's scale (the default run, seeds 0-2)"
    gap = {64: dict.fromkeys((0, 1, 2)), 32: dict.fromkeys((0, 2))}
    assert paper_scale_heading(gap).endswith("(the default run, seeds 0, 2)")
