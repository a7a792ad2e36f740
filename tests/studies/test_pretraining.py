"""The pre-training comparison, by hand (pretraining_rule.md)."""

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from neuroarm.api import compose
from neuroarm.studies.pretraining.measure import (
    HELPS,
    HURTS,
    NONE,
    NOT_JUDGED,
    compare,
    finished_seeds,
    judged,
    strategy_of,
)

# each strategy as the rule defines it: (n_targets, test_targets, train_phase,
# train_cycles, train_order); the tasks trained on follow from them
RULE = {
    "cyclic": (3, None, True, 20, "cyclic"),
    "random": (3, None, True, 20, "random"),
    "double": (3, None, True, 40, "cyclic"),
    "none": (3, None, False, 20, "cyclic"),
    "wider": (6, 3, True, 20, "cyclic"),
}


def design(cfg) -> tuple:
    t = cfg.task
    return (int(cfg.n_targets), t.test_targets, bool(t.train_phase), int(t.train_cycles),
            t.train_order)  # fmt: skip


def test_the_sweep_runs_every_strategy_as_the_rule_defines_it(sweep_configs):
    configs = sweep_configs("+experiment=pretraining")
    assert len(configs) == 50
    found = {}
    for cfg in configs:
        found.setdefault(strategy_of(cfg), set()).add(design(cfg))
    assert found == {name: {rule} for name, rule in RULE.items()}


@pytest.mark.parametrize(
    ("changes", "expected"),
    [
        ({}, "cyclic"),
        ({"n_targets": 6, "task": {"test_targets": 3}}, "wider"),
        # the wider strategy's key without its six targets trains cyclically on three
        ({"task": {"test_targets": 3}}, None),
        ({"task": {"train_cycles": 40}}, "double"),
        ({"task": {"train_cycles": 30}}, None),
        ({"task": {"train_order": "random"}}, "random"),
        ({"task": {"train_phase": False}}, "none"),
        ({"n_targets": 4}, None),
    ],
)
def test_a_record_is_a_strategy_only_if_its_design_is_the_rules(changes, expected):
    from omegaconf import OmegaConf

    cfg = OmegaConf.merge(compose("+experiment=pretraining", "+strategy=cyclic"), changes)
    assert strategy_of(cfg) == expected


def frame(differences: dict[str, list[float]]) -> pd.DataFrame:
    """cyclic test means 800 + 10 seed; each strategy's the cyclic ones plus its list."""
    rows = []
    for seed in range(10):
        base = 800.0 + 10 * seed
        rows.append({"strategy": "cyclic", "seed": seed, "test_mean": base, "test_reach": 80.0})
        for name, d in differences.items():
            rows.append({"strategy": name, "seed": seed, "test_mean": base + d[seed],
                         "test_reach": 80.0 - d[seed] / 10})  # fmt: skip
    return pd.DataFrame(rows)


def test_the_paired_difference_its_interval_p_and_holm_by_hand():
    rng = np.random.default_rng(0)
    faster = list(-100 + rng.normal(0, 20, 10))  # clearly lower test means
    slower = list(100 + rng.normal(0, 20, 10))
    noise = list(rng.normal(0, 20, 10))
    results = compare(frame({"random": faster, "double": slower, "wider": noise}))
    means = results[results.outcome == "test_mean"].set_index("strategy")
    d = np.array(faster)
    assert means.loc["random", "mean difference"] == pytest.approx(d.mean())
    half = stats.t.ppf(0.975, 9) * d.std(ddof=1) / np.sqrt(10)
    assert means.loc["random", "low"] == pytest.approx(d.mean() - half)
    ps = [stats.ttest_1samp(np.array(x), 0).pvalue for x in (faster, slower, noise)]
    order = np.argsort(ps)  # Holm: the k-th smallest p times (m - k), made monotone
    holm = np.empty(3)
    running = 0.0
    for rank, index in enumerate(order):
        running = max(running, min(1.0, (3 - rank) * ps[index]))
        holm[index] = running
    assert list(means["p (Holm)"]) == pytest.approx(list(holm))
    assert means.loc["random", "verdict"] == HELPS
    assert means.loc["double", "verdict"] == HURTS
    assert means.loc["wider", "verdict"] == NONE
    reach = results[results.outcome == "test_reach"].set_index("strategy")
    assert reach.loc["random", "verdict"] == HELPS, "a higher reach rate is better"


ALL = ("cyclic", "random", "double", "none", "wider")


def test_finished_seeds_count_diverged_runs_and_strategies_with_none():
    done = pd.DataFrame({"strategy": ["cyclic", "cyclic", "random"], "seed": [0, 1, 0]})
    diverged = pd.DataFrame({"strategy": ["random"], "seed": [1], "run_name": ["r"]})
    assert finished_seeds(done, diverged) == {
        "cyclic": 2, "random": 2, "double": 0, "none": 0, "wider": 0
    }  # fmt: skip
    nothing = pd.DataFrame(columns=["strategy", "seed", "run_name"])
    assert finished_seeds(pd.DataFrame(), nothing) == dict.fromkeys(ALL, 0)


@pytest.mark.parametrize(
    ("short", "judged_as_ruled"),
    [(None, True), (9, False), (0, False)],  # every strategy at 10; one at 9; one at 0
)
def test_verdicts_wait_for_every_strategys_ten_seeds(short, judged_as_ruled):
    rng = np.random.default_rng(1)
    results = compare(frame({"random": list(-100 + rng.normal(0, 20, 10))}))
    finished = dict.fromkeys(ALL, 10)
    if short is not None:
        finished["wider"] = short
    out = judged(results, finished)
    assert list(out["mean difference"]) == list(results["mean difference"])
    expected = list(results.verdict) if judged_as_ruled else [NOT_JUDGED] * len(results)
    assert list(out.verdict) == expected
    assert HELPS in list(results.verdict)  # the rule's verdict exists to be withheld


def test_the_readme_sentence_per_outcome():
    from neuroarm.studies.target_sets.blocks import pretraining_sentence

    rows = pd.DataFrame(
        {"outcome": ["test_mean"] * 3, "strategy": ["random", "double", "none"],
         "seeds": [10, 10, 9], "mean difference": [-40.04, 12.0, 300.0],
         "low": [-70.0, -5.0, 200.0], "high": [-10.0, 29.0, 400.0],
         "verdict": [HELPS, NONE, HURTS]}
    )  # fmt: skip
    assert pretraining_sentence("test_mean", rows, "on input A") == (
        "- Pre-training against cyclic training, on input A, test mean [steps]: random -40.0 "
        "[-70.0, -10.0] (10 seeds); double +12.0 [-5.0, +29.0] (10 seeds); none +300.0 "
        "[+200.0, +400.0] "
        "(9 seeds). By the rule, helps: random; hurts: none; no difference detected: double."
    )
    waiting = rows.assign(verdict=NOT_JUDGED).iloc[:1]
    assert pretraining_sentence("test_mean", waiting, "on input A").endswith(
        "By the rule, not judged yet (the rule judges once all 50 runs are in)."
    )


def test_the_machines_table_counts_runs_per_strategy_and_machine():
    from neuroarm.studies.pretraining.report import machines

    frame = pd.DataFrame(
        {"strategy": ["random", "cyclic", "cyclic", "random"],
         "machine": ["AMD", "Xeon", "Xeon", "Xeon"]}
    )  # fmt: skip
    table = machines(frame)
    assert list(table.strategy) == ["cyclic", "random"]
    assert table.set_index("strategy").to_dict() == {
        "AMD": {"cyclic": 0, "random": 1}, "Xeon": {"cyclic": 2, "random": 1}
    }  # fmt: skip


@pytest.mark.parametrize(
    ("segments", "expected"),
    [
        (None, ["not recorded"]),
        ([{"at": "t0"}], ["not recorded"]),
        ([{"machine": {"cpu": "AMD"}}], ["AMD"]),
        ([{"machine": {"cpu": "Xeon"}}, {"machine": {"cpu": "AMD"}},
          {"machine": {"cpu": "Xeon"}}], ["Xeon", "AMD"]),  # a run resumed elsewhere
    ],
)  # fmt: skip
def test_the_cpus_a_record_ran_on(segments, expected):
    from neuroarm.recording.provenance import cpus_of

    assert cpus_of({} if segments is None else {"segments": segments}) == expected


@pytest.mark.parametrize(
    ("segments", "expected"),
    [
        (None, ["not recorded"]),
        ([{"machine": {"cpu": "AMD EPYC"}}], ["AMD EPYC"]),  # before the ISA was recorded
        ([{"machine": {"cpu": "AMD EPYC", "isa_level": "x86-64-v3"}},
          {"machine": {"cpu": "AMD EPYC", "isa_level": "x86-64-v4"}},
          {"machine": {"cpu": "AMD EPYC", "isa_level": "x86-64-v3"}}],
         ["AMD EPYC (x86-64-v3)", "AMD EPYC (x86-64-v4)"]),  # one model name, two kinds
    ],
)  # fmt: skip
def test_the_machines_a_record_ran_on_tell_cpu_kinds_apart(segments, expected):
    from neuroarm.recording.provenance import machines_of

    assert machines_of({} if segments is None else {"segments": segments}) == expected


@pytest.mark.parametrize(
    ("machines", "complete", "not_needed"),
    [
        (["AMD EPYC (x86-64-v3)"] * 3, True, True),
        (["AMD EPYC (x86-64-v3)"] * 3, False, False),  # more runs may come from elsewhere
        (["AMD EPYC (x86-64-v3)", "AMD EPYC (x86-64-v3)", "AMD EPYC (x86-64-v4)"], True, False),
        (["not recorded"] * 3, True, False),
    ],
)
def test_the_machine_check_is_not_needed_only_for_a_complete_study_on_one_machine(
    machines, complete, not_needed
):
    from neuroarm.studies.pretraining.report import machine_check_section

    study = pd.DataFrame({"strategy": ["cyclic", "random", "none"], "machine": machines})
    text = "".join(machine_check_section(pd.DataFrame(), pd.DataFrame(), study, complete))
    assert text.startswith("Not needed on this input") is not_needed
    assert ("machine-check rule" in text) is not not_needed
    if not_needed:
        assert "(AMD EPYC (x86-64-v3))" in text


def test_each_input_scaling_is_compared_on_its_own_runs(compose_config, tmp_path):
    """Cyclic and random runs on both inputs, random 100 steps faster on the default and
    300 slower on the calibrated one: each input's pairs are its own three seeds, never
    six pooled, and the report has a section per input."""
    import json

    from omegaconf import OmegaConf
    from synthetic import task_table

    from neuroarm.recording.records import CONFIG_FILE, METADATA_FILE, TASKS_TABLE
    from neuroarm.studies.pretraining import report

    shift = {"joint_range": -100.0, "calibrate": 300.0}
    for scaling, delta in shift.items():
        for strategy in ("cyclic", "random"):
            base = compose_config("+experiment=pretraining", f"+strategy={strategy}",
                                  f"arm.input_scaling.mode={scaling}")  # fmt: skip
            for seed in range(3):
                run_dir = tmp_path / "pretraining" / f"{scaling}_{strategy}_{seed}"
                run_dir.mkdir(parents=True)
                test = [800.0 + 10 * seed + (delta if strategy == "random" else 0.0)] * 4
                task_table([900.0] * 3, test).to_parquet(run_dir / TASKS_TABLE)
                cfg = OmegaConf.merge(base, {"seed": seed})
                (run_dir / CONFIG_FILE).write_text(OmegaConf.to_yaml(cfg))
                (run_dir / METADATA_FILE).write_text(json.dumps(
                    {"experiment_name": "pretraining", "seed": seed, "status": "complete"}
                ))  # fmt: skip
    settings = type("Settings", (), {"results_root": tmp_path})()
    report.write(settings, tmp_path)
    results = pd.read_csv(tmp_path / "pretraining.csv")
    means = results[results.outcome == "test_mean"].set_index("scaling")
    assert means.loc["joint_range", "mean difference"] == pytest.approx(-100.0)
    assert means.loc["calibrate", "mean difference"] == pytest.approx(300.0)
    assert set(means.seeds) == {3}
    text = (tmp_path / "pretraining.md").read_text()
    assert text.index("Under the joint_range scaling") < text.index("Under the calibrated")
