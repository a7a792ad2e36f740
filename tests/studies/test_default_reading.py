"""The default-reading rule on unseen seeds (default_reading_rule.md): which runs it
takes, its decision at and around a tie, and the whole judgement on synthetic records
whose verdicts are known by construction."""

import json
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from omegaconf import OmegaConf
from synthetic import task_table

from neuroarm.recording.records import CONFIG_FILE, METADATA_FILE, TASKS_TABLE
from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.experiments import published
from neuroarm.studies.common.reading_names import under_reading
from neuroarm.studies.default_reading import measure as dr

ROOT = Path(__file__).resolve().parents[2]

N_RESAMPLES = 999
# the rule's four conditions: (experiment override, its key's value)
CONDITIONS = [
    ("fig2_ensemble_size", "n_neurons=5000"),
    ("fig2_ensemble_size", "n_neurons=2500"),
    ("fig4_target_count", "n_targets=5"),
    ("fig4_target_count", "n_targets=9"),
]


@pytest.mark.parametrize(
    ("overrides", "counts"),
    [
        (["seed=3"], True),
        (["seed=9"], True),
        (["seed=2"], False),  # seen by every earlier choice
        (["seed=10"], False),
        (["seed=3", "adaptation.precision=32"], False),
        (["seed=3", "task.target_seed=0"], False),  # the variance study's design
        (["seed=3", "learning_rate=1e-4"], False),
        (["seed=3", "+experiment=fig2_ensemble_size", "n_neurons=10000"], False),
        (["seed=3", "+experiment=fig4_target_count", "n_targets=4"], False),
        (["seed=3", "+experiment=fig4_target_count", "n_targets=9"], True),
        (["seed=3", "+experiment=fig2_ensemble_size", "n_neurons=2500"], True),
        (["seed=3", "+experiment=fig5_training_variants", "task=test_only"], False),
        # Fig 2's sizes at 3 targets only, Table 1's counts at 5000 neurons only
        (["seed=3", "+experiment=fig2_ensemble_size", "n_neurons=2500", "n_targets=5"], False),
        (["seed=3", "+experiment=fig4_target_count", "n_targets=5", "n_neurons=2500"], False),
    ],
)
def test_the_rules_runs(compose_config, overrides, counts):
    if not any(o.startswith("+experiment") for o in overrides):
        overrides = ["+experiment=fig2_ensemble_size", "n_neurons=5000", *overrides]
    cfg = compose_config(*overrides, "reading=spec", "arm.input_scaling.mode=calibrate")
    assert dr.in_rule(cfg) is counts


@pytest.mark.parametrize(
    ("scaling", "expected"),
    [
        ("joint_range", {"best_fit": "gravity x4 / mid", "spec": "gravity x4 / spec"}),
        ("calibrate", {"best_fit": "gravity x4 / mid / scaling calibrate",
                       "spec": "gravity x4 / spec / scaling calibrate"}),
    ],
)  # fmt: skip
def test_the_readings_compared_under_each_scaling(compose_config, scaling, expected):
    assert dr.readings(scaling) == expected
    for key, name in expected.items():
        cfg = compose_config("seed=3", f"reading={key}", f"arm.input_scaling.mode={scaling}")
        assert under_reading(name)(cfg)
        other = "calibrate" if scaling == "joint_range" else "joint_range"
        cfg = compose_config("seed=3", f"reading={key}", f"arm.input_scaling.mode={other}")
        assert not under_reading(name)(cfg)


def test_a_scaling_the_rule_was_not_applied_under_is_refused():
    with pytest.raises(ValueError, match="not 'fixed'"):
        dr.readings("fixed")


@pytest.mark.parametrize(
    ("best", "spec", "finished", "expected"),
    [
        (5, 5, 56, dr.BEST_FIT_STAYS),  # a tie keeps the best fit
        (6, 5, 56, dr.BEST_FIT_STAYS),
        (5, 6, 56, dr.SPEC_BECOMES),
        (0, 0, 56, dr.BEST_FIT_STAYS),
        (5, 6, 55, "not decided yet: 55 of 56 runs finished"),
        (13, 0, 0, "not decided yet: 0 of 56 runs finished"),
    ],
)
def test_the_decision_known_answers(best, spec, finished, expected):
    assert dr.decision({"best_fit": best, "spec": spec}, 13, finished).startswith(expected)


def spread(mean: float, n: int) -> np.ndarray:
    half = (np.arange(n // 2) % 50) + 1.0
    return np.r_[mean - half, mean + half]


# per condition, each seed's (training steps, test steps): Table 1 as published, and
# 2500 neurons reaching 6 of 50 test tasks fewer than 5000 (a deficit of 12.5%)
PAPER_LIKE = {
    "n_neurons=5000": (spread(560.63, 16), spread(650.85, 50)),
    "n_neurons=2500": (spread(560.63, 16), np.r_[spread(650.85, 44), np.full(6, 2000.0)]),
    "n_targets=5": (spread(1390.44, 30), spread(1207.44, 50)),
    "n_targets=9": (spread(870.433, 54), spread(749.965, 50)),
}
FLAT = {key: (spread(700, len(train)), spread(700, 50)) for key, (train, _) in PAPER_LIKE.items()}


def write_runs(
    compose_config, root, reading, outcomes, seeds, status="complete", scaling="joint_range"
):
    for experiment, override in CONDITIONS:
        base = compose_config(
            f"+experiment={experiment}", override, f"reading={reading}",
            f"arm.input_scaling.mode={scaling}",
        )  # fmt: skip
        train, test = outcomes[override]
        for seed in seeds:
            cfg = OmegaConf.merge(base, {"seed": seed})
            run_dir = root / experiment / f"{scaling}_{reading}_{override}_s{seed}"
            run_dir.mkdir(parents=True)
            tasks = task_table(train, test)
            if status == "diverged":
                tasks.loc[tasks.index[-1], "diverged"] = True
            tasks.to_parquet(run_dir / TASKS_TABLE)
            (run_dir / CONFIG_FILE).write_text(OmegaConf.to_yaml(cfg))
            metadata = {"experiment_name": experiment, "seed": seed, "profile": "paper",
                        "status": status, "learning_rate": float(cfg.learning_rate),
                        "n_neurons": int(cfg.n_neurons), "n_targets": int(cfg.n_targets),
                        "task_name": "paper"}  # fmt: skip
            (run_dir / METADATA_FILE).write_text(json.dumps(metadata))


def by_id(judged: dr.Judged) -> dict[str, str]:
    return {row.id: row.verdict for row in judged.rows}


def test_seeds_3_to_9_decide_and_earlier_seeds_do_not_enter(compose_config, tmp_path):
    new = range(3, 10)
    write_runs(compose_config, tmp_path, "best_fit", FLAT, new)
    write_runs(compose_config, tmp_path, "spec", PAPER_LIKE, new)
    # seeds 0-2 of the best fit as published: they must change nothing
    write_runs(compose_config, tmp_path, "best_fit", PAPER_LIKE, range(3))
    # the other scaling's records, the other way round: they must change nothing either
    write_runs(compose_config, tmp_path, "best_fit", PAPER_LIKE, new, scaling="calibrate")
    best, spec = dr.judge(tmp_path, published(), N_RESAMPLES, 0, v.DEFAULT_MARGIN, "joint_range")
    assert (best.key, spec.key) == ("best_fit", "spec")
    assert best.finished == spec.finished == 28
    assert best.diverged == spec.diverged == []
    # as published at every seed: the means, the speed-up and the deficit are reproduced
    for row_id in ("table1_5_mean_test", "table1_9_mean_train", "fewer_tasks_2500"):
        assert by_id(spec)[row_id] == v.REPRODUCED, row_id
    assert all(s == "7/7 reproduced" for s in [r.seeds.split(";")[0] for r in spec.rows][:2])
    # 700 steps everywhere: 42% under the published 1207.44, no deficit
    assert by_id(best)["table1_5_mean_test"] == v.NOT_REPRODUCED
    assert by_id(best)["fewer_tasks_2500"] != v.REPRODUCED
    assert spec.score > best.score
    outcome = dr.decision({"best_fit": best.score, "spec": spec.score}, 13, 56)
    assert outcome.startswith(dr.SPEC_BECOMES)
    # under the calibrated scaling only the best fit's 28 runs exist, as published
    best, spec = dr.judge(tmp_path, published(), N_RESAMPLES, 0, v.DEFAULT_MARGIN, "calibrate")
    assert (best.finished, spec.finished) == (28, 0)
    assert by_id(best)["table1_5_mean_test"] == v.REPRODUCED


def test_a_diverged_run_is_finished_named_and_not_reproduced(compose_config, tmp_path):
    write_runs(compose_config, tmp_path, "spec", PAPER_LIKE, range(3, 9))
    write_runs(compose_config, tmp_path, "spec", PAPER_LIKE, [9], status="diverged")
    _, spec = dr.judge(tmp_path, published(), N_RESAMPLES, 0, v.DEFAULT_MARGIN, "joint_range")
    assert spec.finished == 28
    assert len(spec.diverged) == 4 and all(name.endswith("_s9") for name in spec.diverged)
    assert by_id(spec)["table1_5_mean_test"] == v.DIVERGED


def test_a_pooled_match_that_four_of_seven_seeds_miss_is_seeds_disagree(compose_config, tmp_path):
    # Table 1's 5-target test mean: seeds 3-5 at the published 1207.44, seeds 6-7 400 steps
    # under it and seeds 8-9 400 over: the pooled mean is the published one, but only 3
    # of the 7 seeds reproduce it
    write_runs(compose_config, tmp_path, "spec", PAPER_LIKE, range(3, 6))
    for seeds, shift in ((range(6, 8), -400.0), (range(8, 10), 400.0)):
        shifted = {**PAPER_LIKE, "n_targets=5": (PAPER_LIKE["n_targets=5"][0],
                                                 PAPER_LIKE["n_targets=5"][1] + shift)}  # fmt: skip
        write_runs(compose_config, tmp_path, "spec", shifted, seeds)
    _, spec = dr.judge(tmp_path, published(), N_RESAMPLES, 0, v.DEFAULT_MARGIN, "joint_range")
    row = next(r for r in spec.rows if r.id == "table1_5_mean_test")
    assert row.ours == "1207.4" and row.seeds.startswith("3/7 reproduced")
    assert row.verdict == v.SEEDS_DISAGREE


def test_the_readme_block_gives_both_scores_and_the_decision_per_scaling(tmp_path):
    from neuroarm.studies.blocks import BLOCKS

    assert BLOCKS["default-reading"](tmp_path) == "Seeds 3-9: not run yet.\n"
    (tmp_path / "paper_figures").mkdir()
    pd.DataFrame(
        {"scaling": ["joint_range", "joint_range", "calibrate", "calibrate"],
         "reading": ["best_fit", "spec"] * 2, "score": [4, 6, 6, 3], "numbers": [13] * 4,
         "finished": [28, 27, 28, 28], "runs": [28] * 4,
         "decision": ["not decided yet: 55 of 56"] * 2 + ["the best fit stays"] * 2}
    ).to_csv(tmp_path / "paper_figures" / "default_reading.csv", index=False)  # fmt: skip
    assert BLOCKS["default-reading"](tmp_path) == (
        "- `joint_range`, seeds 3-9: `best_fit` 4 of 13 (28 of 28 runs), `spec` 6 of 13 "
        "(27 of 28 runs); not decided yet: 55 of 56.\n"
        "- `calibrate`, seeds 3-9: `best_fit` 6 of 13 (28 of 28 runs), `spec` 3 of 13 "
        "(28 of 28 runs); the best fit stays.\n"
    )


def claims_commands(reading: str, scaling: str = "joint_range") -> list[list[str]]:
    """The arguments of each ``$(CLAIM_RUN)`` line of the Makefile's ``claims`` recipe, for
    one reading and ``CLAIM_SCALING``, as the shell would pass them."""
    makefile = (ROOT / "Makefile").read_text()
    # CLAIM_RUN gives every line the scaling, the default input's unless told
    assert "CLAIM_SCALING ?= joint_range\n" in makefile
    assert "arm.input_scaling.mode=$(CLAIM_SCALING)" in makefile.split("\nCLAIM_RUN =")[1]
    recipe = makefile.split("\nclaims:")[1].split("\n\n")[0]
    return [
        [*line.split("$(CLAIM_RUN)")[1].split("||")[0].replace("$$reading", reading).split(),
         f"arm.input_scaling.mode={scaling}"]
        for line in recipe.splitlines()
        if "$(CLAIM_RUN)" in line
    ]  # fmt: skip


@pytest.mark.parametrize("scaling", dr.SCALINGS)
@pytest.mark.parametrize("reading", dr.KEYS)
def test_make_claims_runs_the_rules_28_runs_of_each_reading(sweep_configs, reading, scaling):
    """The recipe's first two lines are the default-reading rule's runs: each of the four
    conditions at each new seed once, under the reading, all counted by ``in_rule``."""
    commands = claims_commands(reading, scaling)[:2]
    configs = [cfg for command in commands for cfg in sweep_configs(*command)]
    assert all(dr.in_rule(cfg) for cfg in configs)
    assert all(under_reading(dr.readings(scaling)[reading])(cfg) for cfg in configs)
    found = sorted((cfg.experiment_name, int(cfg.n_neurons), int(cfg.n_targets), int(cfg.seed))
                   for cfg in configs)  # fmt: skip
    conditions = [("fig2_ensemble_size", 2500, 3), ("fig2_ensemble_size", 5000, 3),
                  ("fig4_target_count", 5000, 5), ("fig4_target_count", 5000, 9)]  # fmt: skip
    assert found == sorted((*c, seed) for c in conditions for seed in range(3, 10))


@pytest.mark.parametrize("reading", dr.KEYS)
def test_make_claims_runs_the_variance_rules_two_designs(sweep_configs, reading):
    """The recipe's last two lines (variance_rule.md): ten network seeds on target set 0,
    ten target sets with network seed 0, at 5000 neurons, 3 targets, 64 bits."""
    from neuroarm.studies.variance.measure import EXPERIMENT

    lines = claims_commands(reading)[-2:]
    network, targets = (sweep_configs(*command) for command in lines)
    for cfg in network + targets:
        assert cfg.experiment_name == EXPERIMENT and under_reading(
            dr.readings("joint_range")[reading]
        )(cfg)
        assert (int(cfg.n_neurons), int(cfg.n_targets), int(cfg.adaptation.precision)) == (
            5000, 3, 64,
        )  # fmt: skip
    assert sorted((int(c.seed), int(c.task.target_seed)) for c in network) == [
        (s, 0) for s in range(10)
    ]
    assert sorted((int(c.seed), int(c.task.target_seed)) for c in targets) == [
        (0, t) for t in range(10)
    ]
