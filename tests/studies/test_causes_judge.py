"""The causes rule's judgements H1-H5 on synthetic runs whose answer is worked by hand:
each threshold just inside, at and just outside."""

import itertools
import math

import numpy as np
import pandas as pd
import pytest
from synthetic import stored_config

from neuroarm.studies.causes import judge as j
from neuroarm.studies.causes import measure as m
from neuroarm.studies.common.stats import TInterval
from neuroarm.studies.distance.measure import Law

LAW = Law(0.0, 2000.0, (0.0, 0.0), (2000.0, 2000.0), 1)
LAWS = {"joint_range": LAW, "calibrate": LAW}


def study(test_mean=lambda r: 500.0, completion=lambda r: 1.0, mean_d=0.25, seeds=m.SEEDS):
    """Every run of the study; ``test_mean`` and ``completion`` map a row's dict (its
    region, scaling, reach, row, seed) to its value."""
    rows = []
    for region, scaling, reach, row, seed in itertools.product(
        m.REGIONS, m.SCALINGS, m.REACHES.values(), m.ROWS, seeds
    ):
        if row in m.FIRST_TOUCH_ONLY and reach != m.FIRST_TOUCH:
            continue
        r = {"region": region, "scaling": scaling, "reach": reach, "row": row, "seed": seed}
        rows.append({**r, "status": "complete", "test_mean": test_mean(r), "train_mean": 600.0,
                     "test_reach": 1.0, "train_reach": 1.0, "completion": completion(r),
                     "test_timeouts": 0.0, "input_clipped": 0.0, "saturation": "not saturated",
                     "mean_d": mean_d, "run_name": "_".join(map(str, r.values())),
                     "run_dir": None})  # fmt: skip
    return pd.DataFrame(rows, columns=m.COLUMNS)


def test_the_study_has_234_runs():
    assert m.EXPECTED_RUNS == 234 and len(study()) == 234


@pytest.mark.parametrize(
    "e, label",
    [
        (0.0999, j.EXPLAINS),
        (0.1001, j.DOES_NOT_EXPLAIN),
        (-0.0999, j.EXPLAINS),
        (-0.1001, j.DOES_NOT_EXPLAIN),
    ],
)
def test_h1_labels_each_region_at_its_bounds(e, label):
    # predicted 2000 * 0.25 = 500; observed 500 / (1 + e) gives e exactly, every cell alike
    runs = study(test_mean=lambda r: 500.0 / (1.0 + e))
    hypothesis = j.h1(runs, LAWS)
    assert {g.label for g in hypothesis.groups} == {label}
    assert hypothesis.verdict == (j.CONFIRMED if label == j.EXPLAINS else j.REFUTED)


def test_h1_straddling_the_bound_is_inconclusive_and_only_joint_range_judges():
    # joint_range cells alternate e = 0 and 0.2 by row: mean 0.1 with an interval past
    # the bound; calibrate far off, which H1 does not judge
    def observed(r):
        if r["scaling"] == "calibrate":
            return 250.0
        return 500.0 / (1.2 if r["row"] in ("R1", "R3", "R5") else 1.0)

    hypothesis = j.h1(study(test_mean=observed), LAWS)
    labels = {(g.keys["region"], g.keys["scaling"]): g.label for g in hypothesis.groups}
    assert {labels[(r, "joint_range")] for r in m.REGIONS} == {j.INCONCLUSIVE}
    assert {labels[(r, "calibrate")] for r in m.REGIONS} == {j.DOES_NOT_EXPLAIN}
    assert hypothesis.verdict == j.INCONCLUSIVE


def test_h1_uses_rows_r1_to_r6_at_first_touch_only():
    cells = j.h1_cells(study(), LAWS, m.FIRST_TOUCH, j.H1_ROWS)
    assert set(cells.row) == set(j.H1_ROWS) and len(cells) == 3 * 2 * 6


@pytest.mark.parametrize(
    "ratio, label, verdict",
    [
        (1.25, j.SLOWS, j.CONFIRMED),
        (1.0, j.NO_DIFFERENCE, j.REFUTED),  # an interval of width 0 at 0 contains 0
        (0.8, j.SPEEDS, j.REFUTED),
    ],
)
def test_h2_by_the_ratio_of_the_scalings(ratio, label, verdict):
    runs = study(test_mean=lambda r: 500.0 * (ratio if r["scaling"] == "calibrate" else 1.0))
    hypothesis = j.h2(runs)
    assert {g.label for g in hypothesis.groups} == {label}
    assert hypothesis.verdict == verdict
    # 18 pairs per first-touch group (6 rows + R5, 3 seeds: 7 x 3 = 21), 18 with the dwell
    sizes = {g.keys["reach"]: g.interval.n for g in hypothesis.groups}
    assert sizes == {m.FIRST_TOUCH: 21, m.DWELL: 18}
    assert hypothesis.groups[0].interval.mean == pytest.approx(math.log(ratio))


@pytest.mark.parametrize(
    "cost, label, verdict",
    [
        (60.0, j.DWELL_MORE, j.CONFIRMED),
        (50.0, j.DWELL_HELD, j.CONFIRMED),  # lower bound at 50: not above it
        (40.0, j.DWELL_LESS, j.CONFIRMED),
        (0.0, j.NO_DIFFERENCE, j.REFUTED),
        (-10.0, j.NO_DIFFERENCE, j.INCONCLUSIVE),  # below 0: neither above nor containing 0
    ],
)
def test_h3_by_what_the_dwell_costs(cost, label, verdict):
    runs = study(test_mean=lambda r: 500.0 + (cost if r["reach"] == m.DWELL else 0.0))
    hypothesis = j.h3(runs)
    assert {g.label for g in hypothesis.groups} == {label}
    assert hypothesis.verdict == verdict
    assert {g.interval.n for g in hypothesis.groups} == {18}  # 6 rows x 3 seeds


def test_h3_with_spread_uses_the_t_interval():
    # D = 50 + 20 or 50 - 20 alternating over 18 units: mean 50, sd 20.58, half-width
    # t(0.975, 17) 20.58 / sqrt(18) = 10.23: the interval 39.8-60.2 lies above 0, holds 50
    offsets = {}

    def observed(r):
        if r["reach"] != m.DWELL:
            return 500.0
        key = (r["region"], r["scaling"])
        offsets[key] = offsets.get(key, 0) + 1
        return 550.0 + (20.0 if offsets[key] % 2 else -20.0)

    hypothesis = j.h3(study(test_mean=observed))
    group = hypothesis.groups[0]
    sd = np.std([20.0, -20.0] * 9, ddof=1)
    assert group.interval.high - 50.0 == pytest.approx(2.109816 * sd / math.sqrt(18), rel=1e-5)
    assert group.label == j.DWELL_HELD


@pytest.mark.parametrize(
    "c2500, verdict",
    [
        (0.96, j.CONFIRMED),  # deficit 4
        (0.9501, j.CONFIRMED),  # deficit 4.99
        (0.949, j.REFUTED),  # deficit 5.1
        (1.051, j.REFUTED),  # deficit -5.1
    ],
)
def test_h4_by_the_deficit_of_r3_against_r4(c2500, verdict):
    runs = study(completion=lambda r: c2500 if r["row"] == "R3" else 1.0)
    hypothesis = j.h4(runs)
    assert hypothesis.groups[0].interval.n == 36
    assert hypothesis.groups[0].interval.mean == pytest.approx(100 * (1 - c2500))
    assert hypothesis.verdict == verdict


def test_h4_straddling_the_bound_is_inconclusive():
    # deficits 0 at seed 200, 7.5 at 201 and 202: mean 5, an interval across +5
    runs = study(
        completion=lambda r: (1.0 if r["seed"] == 200 else 0.925) if r["row"] == "R3" else 1.0
    )
    assert j.h4(runs).verdict == j.INCONCLUSIVE


@pytest.mark.parametrize(
    "ratio, verdict",
    [(1.1, j.CONFIRMED), (0.9, j.CONFIRMED), (1.1001, j.REFUTED), (0.8999, j.REFUTED)],
)
def test_h5_by_the_ratio_of_r6_to_r4(ratio, verdict):
    runs = study(test_mean=lambda r: 500.0 * (ratio if r["row"] == "R6" else 1.0))
    hypothesis = j.h5(runs)
    assert hypothesis.groups[0].interval.n == 36
    assert hypothesis.verdict == verdict


def test_a_diverged_run_leaves_every_comparison():
    runs = study()
    runs.loc[(runs.row == "R6") & (runs.seed == 200), "status"] = "diverged"
    assert j.h5(runs).groups[0].interval.n == 36 - 12
    near = j.near_1400(runs)
    assert near.seeds.unique().tolist() == [2] and (near.diverged != "").all()


def test_near_1400_and_not_completed_at_their_bounds():
    runs = study(test_mean=lambda r: 1400 * 1.15 if r["region"] == "mid" else 1400 * 1.16)
    runs.loc[runs.row == "R7", "test_timeouts"] = np.where(
        runs[runs.row == "R7"].region == "mid", 0.5, 0.49
    )
    near = j.near_1400(runs)
    assert near.groupby("region")["within 15% of 1400"].all().to_dict() == {
        "mid": True, "reference": False, "spec": False}  # fmt: skip
    done = j.not_completed(runs)
    assert done.groupby("region")["at least half"].all().to_dict() == {
        "mid": True, "reference": False, "spec": False}  # fmt: skip


def test_verdicts_wait_for_every_run():
    runs = study()
    waiting = j.all_hypotheses(runs.iloc[:-1], LAWS)
    assert {h.verdict for h in waiting} == {"not judged yet: 233 of 234 runs finished"}
    assert j.all_hypotheses(runs, LAWS)[0].verdict == j.CONFIRMED


def test_two_records_of_one_cell_are_refused():
    runs = study()
    with pytest.raises(m.DuplicateRuns, match="two finished records"):
        m.refuse_duplicates(pd.concat([runs, runs.iloc[:1]]))


def config(**changes):
    base = {
        "profile": "paper", "seed": 200, "learning_rate": 5e-5, "n_targets": 6, "n_neurons": 5000,
        "task": {"name": "paper", "threshold": 0.02, "dwell_steps": 0, "target_seed": None},
        "adaptation": {"name": "network", "precision": 64, "input_map": "sct", "n_ensembles": 5,
                       "radius": None, "pes_reference_neurons": None},
        "load": {"name": "extra_gravity", "factor": 4.0},
        "controller": {"kv": None, "vmax": 0.5},
        "arm": {"model": "jaco2", "input_scaling": {"mode": "calibrate"},
                "targets": {"perturbation": 0.6, "min_separation": 0.15}},
    }  # fmt: skip
    return stored_config(base, **changes)


@pytest.mark.parametrize(
    "changes, expected",
    [
        ({}, ("spec", "calibrate", m.FIRST_TOUCH)),
        ({"task.dwell_steps": 50}, ("spec", "calibrate", m.DWELL)),
        ({"task.dwell_steps": 49}, None),
        ({"seed": 3}, None),
        ({"task.target_seed": 201}, None),
        ({"load.factor": 2.0}, None),
        ({"adaptation.n_ensembles": 1}, None),
        ({"adaptation.precision": 32}, None),
        ({"adaptation.pes_reference_neurons": 5000}, None),
        ({"arm.targets.perturbation": 0.5}, None),  # a region with no name
        ({"profile": "quick"}, None),
    ],
)
def test_the_rules_readings(changes, expected):
    assert m.reading_of_run(config(**changes)) == expected


@pytest.mark.parametrize(
    "changes, expected",
    [
        ({}, "R1"),
        ({"n_targets": 9}, "R2"),
        ({"n_targets": 3, "n_neurons": 10000}, "R5"),
        ({"n_targets": 3, "learning_rate": 1e-3}, "R6"),
        ({"n_targets": 3, "learning_rate": 1e-5}, "R7"),
        ({"n_targets": 3, "learning_rate": 5.0001e-5}, None),
        ({"n_targets": 4}, None),
    ],
)
def test_the_rules_rows(changes, expected):
    assert m.row_of(config(**changes)) == expected


def test_the_interval_bounds_are_closed():
    interval = TInterval(0.0, -0.1, 0.1, 5)
    assert interval.inside(-0.1, 0.1) and not interval.outside(-0.1, 0.1)
    assert not TInterval(0.0, -0.1, 0.1000001, 5).inside(-0.1, 0.1)
    assert TInterval(0.2, 0.1000001, 0.3, 5).outside(-0.1, 0.1)
    assert not TInterval(0.2, 0.1, 0.3, 5).outside(-0.1, 0.1)
    assert interval.contains(0.1) and not TInterval(1.0, 0.0, 2.0, 5).above(0.0)
    assert not TInterval(1.0, float("nan"), float("nan"), 1).contains(1.0)


def test_the_report_names_every_hypothesis_and_cell(tmp_path, monkeypatch):
    from types import SimpleNamespace

    from neuroarm.studies.causes import report

    runs = study(test_mean=lambda r: 500.0 * (1.25 if r["scaling"] == "calibrate" else 1.0))
    runs.loc[0, "status"] = "diverged"
    monkeypatch.setattr(report.m, "study_runs", lambda root: runs)
    monkeypatch.setattr(report.claims, "laws_of", lambda root: LAWS)
    scores = pd.DataFrame([{"region": "mid", "scaling": "joint_range", "reach": m.FIRST_TOUCH,
                            "score": 4}, {"region": "spec", "scaling": "joint_range",
                            "reach": m.FIRST_TOUCH, "score": 6}])  # fmt: skip
    monkeypatch.setattr(report.claims, "reading_scores", lambda evidence: scores)
    written = report.write(SimpleNamespace(results_root=tmp_path), tmp_path)
    assert sorted(p.name for p in written) == ["causes.csv", "causes.md", "causes.png"]
    text = (tmp_path / "causes.md").read_text()
    assert f"`{runs.run_name[0]}`" in text  # the diverged run, by name
    assert "| H2 input scaling | confirmed |" in text
    assert "1.250 [1.250, 1.250]" in text  # the scaling ratio, as exp(mean ln)
    assert text.count("| mid | joint_range | first touch | R") == 7
    assert "spec / joint_range / first touch replaces best_fit as the default (6 against 4)" in text


def test_the_report_of_no_runs_says_so(tmp_path):
    from types import SimpleNamespace

    from neuroarm.studies.causes import report

    written = report.write(SimpleNamespace(results_root=tmp_path), tmp_path)
    assert [p.name for p in written] == ["causes.md", "causes.png"]
    assert "Not run yet" in written[0].read_text()
