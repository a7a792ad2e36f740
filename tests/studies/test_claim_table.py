"""The claims rule (claims_rule.md), on hand-made verdicts and seeds."""

import math
import re

import numpy as np
import pandas as pd
import pytest
from conftest import ROOT
from scipy import stats

from neuroarm.studies.common import prediction as predict
from neuroarm.studies.common import verdicts as v
from neuroarm.studies.common.experiments import published
from neuroarm.studies.paper import claim_table as ct
from neuroarm.studies.paper import claims_page

RULE = ROOT / "src" / "neuroarm" / "studies" / "paper" / "claims_rule.md"


def rows(**verdicts_and_ours) -> dict[str, pd.Series]:
    """Comparison rows by id: each value a verdict, or (verdict, ours[, cause])."""
    out = {}
    for number, given in verdicts_and_ours.items():
        verdict, ours, cause = (given, "1.0", "") if isinstance(given, str) else (*given, "")[:3]
        out[number] = pd.Series({"id": number, "verdict": verdict, "ours": ours,
                                 "published": "1", "cause": cause})  # fmt: skip
    return out


def claim(*judged: str, size: str | None = None) -> ct.Claim:
    return ct.Claim("C", "says", judged, size=size)


BOUNDS = {"speedup": 20.0, "deficit": 17.5}


def test_every_number_belongs_to_exactly_one_claim():
    ids = list(pd.read_csv(ROOT / "paper_figures" / "comparison.csv", dtype=str).id)
    owned = [n for c in ct.claims() for n in (*c.judged, *c.shown)]
    assert len(ids) == 43 and sorted(owned) == sorted(ids)


def test_the_claims_file_holds_the_rules_table():
    """Each claim's id and words as the rule's table gives them, in its order."""
    table = re.findall(r"^\| (C\d+) \| (.+?) \| ", RULE.read_text(), flags=re.M)
    assert [(c.id, c.says) for c in ct.claims()] == table
    judged_counts = {"C1": 12, "C2": 3, "C3": 6, "C10": 3}
    for c in ct.claims():
        assert len(c.judged) == judged_counts.get(c.id, 1), c.id


def test_the_size_bounds_come_from_the_published_values_and_their_slack():
    assert ct.size_bounds(published()) == {"speedup": 20.0, "deficit": 17.5}


@pytest.mark.parametrize(
    ("verdicts", "expected"),
    [
        ([v.REPRODUCED, v.NOT_RUN], ct.NOT_YET),  # step 1
        ([v.REPRODUCED, "partial: 3 of 6 tasks"], ct.NOT_YET),
        ([v.DIVERGED, v.NOT_REPRODUCED], v.DIVERGED),  # step 2
        ([v.REPRODUCED, v.REPRODUCED], ct.HOLDS),  # step 3
        ([v.REPRODUCED, v.DIRECTION], ct.DIRECTION_ONLY),  # step 5 (no size)
        ([v.REPRODUCED, v.NOT_REPRODUCED, v.NOT_REPRODUCED], "holds in part (1 of 3)"),  # 6
        ([v.DIRECTION, v.SEEDS_DISAGREE], "holds in part (1 of 2)"),
        ([v.NOT_REPRODUCED, v.SEEDS_DISAGREE], ct.DOES_NOT_HOLD),  # step 7
    ],
)
def test_each_step_of_the_first_verdict(verdicts, expected):
    numbers = [f"n{i}" for i in range(len(verdicts))]
    given = rows(**dict(zip(numbers, verdicts, strict=True)))
    assert ct.first_verdict(claim(*numbers), given, BOUNDS) == expected


@pytest.mark.parametrize(
    ("size", "ours", "expected"),
    [
        ("speedup", "20.0", ct.DIRECTION_ONLY),  # at the bound: not beyond it
        ("speedup", "20.1", ct.LARGER),  # just past
        ("deficit", "17.5", ct.DIRECTION_ONLY),
        ("deficit", "17.6", ct.LARGER),
    ],
)
def test_larger_starts_just_past_the_published_band(size, ours, expected):
    given = rows(a=v.REPRODUCED, b=(v.DIRECTION, ours), c=(v.DIRECTION, "33.0"))
    assert ct.first_verdict(claim("a", "b", "c", size=size), given, BOUNDS) == expected


def test_a_size_claim_with_a_number_that_does_not_hold_is_in_part():
    given = rows(a=(v.DIRECTION, "33.0"), b=v.NOT_REPRODUCED)
    assert ct.first_verdict(claim("a", "b", size="speedup"), given, BOUNDS) == (
        "holds in part (1 of 2)"
    )


@pytest.mark.parametrize("m", [1, 3, 12])
def test_the_bonferroni_level_against_scipys_t_quantile(m):
    """Raw scale, five seeds: the half-width is t(1 - 0.05/(2m), 4) sd sqrt(1 + 1/5)."""
    values = [700.0, 760.0, 800.0, 850.0, 900.0]
    got = predict.prediction_interval(values, None, ct.bonferroni_level(m))
    sd = np.std(values, ddof=1)
    half = stats.t.ppf(1 - 0.05 / (2 * m), 4) * sd * math.sqrt(1 + 1 / 5)
    assert (got.high - got.low) / 2 == pytest.approx(half, rel=1e-12)
    assert ct.bonferroni_level(m) == pytest.approx(1 - 0.05 / m)


STEPS = predict.Scale(predict.STEPS, max_steps=2000)


def draws(values, published):
    return predict.Draws(tuple(values), predict.Target(published), STEPS)


def test_the_second_verdict_counts_the_intervals_that_exclude_the_paper():
    tight = [800.0, 810.0, 820.0, 830.0, 840.0]
    given = rows(a=v.REPRODUCED, b=v.NOT_REPRODUCED)
    both = claim("a", "b")
    holding = {"a": draws(tight, 820.0), "b": draws(tight, 825.0)}
    assert ct.second_verdict(both, given, holding) == predict.PLAUSIBLE
    one_out = {"a": draws(tight, 820.0), "b": draws(tight, 1500.0)}
    assert ct.second_verdict(both, given, one_out) == f"{predict.NOT_PLAUSIBLE} (1 of 2)"
    wide = [200.0, 900.0, 1700.0]
    assert ct.second_verdict(both, given, {"a": draws(wide, 800.0), "b": draws(wide, 800.0)}) == (
        f"{predict.UNINFORMATIVE} (3 seeds)"
    )


def test_a_claim_without_any_interval_reads_no_interval():
    """claims_no_interval_rule.md: no interval at all is not 'uninformative'; one wide
    interval beside a bound makes the claim uninformative with that number's seeds, and
    an informative one is judged as before."""
    given = rows(bound=v.REPRODUCED, shape=v.NOT_REPRODUCED, a=v.REPRODUCED)
    assert ct.second_verdict(claim("bound", "shape"), given, {}) == ct.NO_INTERVAL
    assert ct.second_verdict(claim("bound"), given, {}) == "no interval (a bound or a shape)"
    wide = {"a": draws([200.0, 900.0, 1700.0, 400.0], 800.0)}
    assert ct.second_verdict(claim("bound", "a"), given, wide) == (
        f"{predict.UNINFORMATIVE} (4 seeds)"
    )
    tight = {"a": draws([800.0, 810.0, 820.0, 830.0, 840.0], 1500.0)}
    assert ct.second_verdict(claim("bound", "a"), given, tight) == (
        f"{predict.NOT_PLAUSIBLE} (1 of 2)"
    )


def test_the_bonferroni_level_can_hold_what_95_percent_excludes():
    """A published value just past the 95% interval's end of one number of three is
    inside the 1 - 0.05/3 interval: the claim's value is a plausible draw."""
    tight = [800.0, 810.0, 820.0, 830.0, 840.0]
    just_past = predict.prediction_interval(tight, STEPS).high + 1.0
    assert not predict.plausible(tight, just_past, STEPS)
    given = rows(a=v.REPRODUCED, b=v.REPRODUCED, c=v.NOT_REPRODUCED)
    found = {"a": draws(tight, 820.0), "b": draws(tight, 820.0), "c": draws(tight, just_past)}
    assert ct.second_verdict(claim("a", "b", "c"), given, found) == predict.PLAUSIBLE


@pytest.mark.parametrize(("ps", "expected"), [
    ([0.01, 0.02, 0.2, 0.3], predict.PLAUSIBLE),  # half on the published side: not fewer
    ([0.01, 0.2, 0.3, 0.4], f"{predict.NOT_PLAUSIBLE} (1 of 1)"),  # fewer than half
])  # fmt: skip
def test_a_class_valued_p_excludes_the_paper_when_fewer_than_half_agree(ps, expected):
    found = {"p": predict.Draws(tuple(ps), predict.Target(p_class="<0.05"), STEPS)}
    assert ct.second_verdict(claim("p"), rows(p=v.NOT_REPRODUCED), found) == expected


def test_the_cause_named_for_the_most_numbers_comes_first():
    given = rows(
        a=(v.NOT_REPRODUCED, "1", "explained by distance. the rest"),
        b=(v.NOT_REPRODUCED, "1", "explained by dwell, distance. the rest"),
        c=(v.NOT_REPRODUCED, "1", "no tested cause explains it. the rest"),
    )
    assert ct.claim_cause(claim("a", "b", "c"), given) == "distance"
    assert ct.claim_cause(claim("c"), given) == ct.NO_CAUSE
    coded = rows(a=(v.NOT_REPRODUCED, "1", "explained by H2, H3. the rest"))
    assert ct.claim_cause(claim("a"), coded) == "H2 (input scaling)"


def test_the_overall_answer_is_read_from_the_table_in_at_most_five_sentences():
    table = pd.DataFrame({
        "claim": ["C1", "C2", "C3", "C4"],
        "does our value hold": [ct.HOLDS, ct.LARGER, "holds in part (1 of 3)", ct.DOES_NOT_HOLD],
        "cause": ["", "", "distance", ct.NO_CAUSE],
    })  # fmt: skip
    text = ct.overall(table)
    assert text == (
        "Of the paper's 4 claims, 2 hold (C2 by more than the paper says), 0 hold in "
        "direction only, 1 in part (C3) and 1 does not hold (C4). The measured cause of "
        "each that does not hold or holds in part: C3, distance; C4, no measured cause."
    )
    assert len(re.findall(r"[.!?](\s|$)", text)) <= 5


def test_the_table_waits_for_the_causes_study_and_then_applies(tmp_path):
    """claims.md says what it waits for until the causes study has all its runs; then
    claims.csv holds one row per claim and claims.md the answer above the table."""
    from types import SimpleNamespace

    from neuroarm.studies.paper.outputs import claims_outputs

    rows = pd.read_csv(ROOT / "paper_figures" / "comparison.csv", dtype=str).fillna("")
    comparison = SimpleNamespace(draws={})
    waiting = SimpleNamespace(finished=False, runs=[0] * 7)
    (md,) = claims_outputs(rows, comparison, waiting, "gravity x4 / mid", tmp_path)
    assert "Not applied yet" in md.read_text() and "(7 of 234 finished)" in md.read_text()
    done = SimpleNamespace(finished=True, runs=[0] * 234)
    csv, md = claims_outputs(rows, comparison, done, "gravity x4 / mid", tmp_path)
    table = pd.read_csv(csv)
    assert list(table.claim) == [f"C{i}" for i in range(1, 12)]
    assert ct.overall(table.fillna("")) in md.read_text()


def test_the_readmes_answer_and_claim_table_are_read_from_claims_md(tmp_path):
    """Before the rule applies the answer block is claims.md's waiting line and the table
    block says it follows; after, the answer is the overall paragraph (recomputed here
    from claims.csv) and the table has one line per claim under its header."""
    from types import SimpleNamespace

    from neuroarm.studies.paper import blocks
    from neuroarm.studies.paper.outputs import claims_outputs

    out = tmp_path / "paper_figures"
    out.mkdir()
    rows = pd.read_csv(ROOT / "paper_figures" / "comparison.csv", dtype=str).fillna("")
    comparison = SimpleNamespace(draws={})
    claims_outputs(rows, comparison, SimpleNamespace(finished=False, runs=[0] * 7), "r", out)
    assert blocks.answer(tmp_path).startswith("Under reading `r`. Not applied yet")
    assert "(7 of 234 finished)" in blocks.answer(tmp_path)
    assert blocks.claims(tmp_path) == "The claim table follows once the claims rule applies.\n"
    done = SimpleNamespace(finished=True, runs=[0] * 234)
    csv, _ = claims_outputs(rows, comparison, done, "r", out)
    assert blocks.answer(tmp_path) == ct.overall(pd.read_csv(csv).fillna("")) + "\n"
    lines = blocks.claims(tmp_path).splitlines()
    assert len(lines) == 2 + 11 and lines[0].startswith("| claim |")


def test_the_answer_carries_the_ten_seed_progress_line(tmp_path):
    """claims_ten_seeds_rule.md: the default reading's claims.md says how many of the 42
    runs are in; the README's answer carries that line with the overall paragraph."""
    from types import SimpleNamespace

    from neuroarm.studies.paper import blocks
    from neuroarm.studies.paper.outputs import claims_outputs

    out = tmp_path / "paper_figures"
    out.mkdir()
    rows = pd.read_csv(ROOT / "paper_figures" / "comparison.csv", dtype=str).fillna("")
    done = SimpleNamespace(finished=True, runs=[0] * 234)
    csv, _ = claims_outputs(rows, SimpleNamespace(draws={}), done, "r", out, ten_seeds=17)
    overall = ct.overall(pd.read_csv(csv).fillna(""))
    assert blocks.answer(tmp_path) == (
        f"{overall}\n\nFigs 3 and 5 at ten seeds: 17 of 42 runs in; until all are, this "
        "table is a state of progress, not the result "
        "(`src/neuroarm/studies/paper/claims_ten_seeds_rule.md`).\n"
    )
    claims_outputs(rows, SimpleNamespace(draws={}), done, "r", out, ten_seeds=42)
    rule = "(`src/neuroarm/studies/paper/claims_ten_seeds_rule.md`)"
    assert blocks.answer(tmp_path).endswith(f"ten seeds: all 42 runs in {rule}.\n")


@pytest.mark.parametrize(("cells", "expected"), [
    (["10/10 reproduced; s0: ..."], "10"),
    (["3/3 reproduced; s0: ...", "4/10 reproduced; s0: ..."], "3-10"),
    (["", "2/6 reproduced; s0: ..."], "1-6"),  # no per-seed verdicts: one seed
    ([""], "1"),
])  # fmt: skip
def test_the_seeds_a_claim_rests_on(cells, expected):
    given = {f"n{i}": pd.Series({"seeds": cell}) for i, cell in enumerate(cells)}
    assert ct.seeds_of(claim(*given), given) == expected


def test_the_ten_seed_runs_are_counted_finished_and_at_their_seeds():
    """By hand: fig3 lr 1e-3 finished at seeds 3 and 4 and running at 5 (2); lr 5e-5 at
    seed 3 is the default condition, not one of the 42 (0); fig5 A finished at seeds 0-2
    and 9 (1)."""
    from neuroarm.studies.common.experiments import ConditionRuns

    def runs(**status):
        return ConditionRuns(None, status={int(k[1:]): v for k, v in status.items()})

    study = {
        "fig3_learning_rate": {1e-3: runs(s3="complete", s4="diverged", s5="running"),
                               5e-5: runs(s3="complete")},
        "fig5_training_variants": {"no_learning": runs(s0="complete", s1="complete",
                                                       s2="complete", s9="complete")},
    }  # fmt: skip
    assert claims_page.ten_seed_runs_in(study) == 3
    assert claims_page.TEN_SEED_RUNS == 42


def test_the_ten_seed_conditions_are_the_makefiles():
    makefile = (ROOT / "Makefile").read_text()
    seeds = re.search(r"^TEN_SEEDS = (.+)$", makefile, flags=re.M)[1]
    assert tuple(int(s) for s in seeds.split(",")) == claims_page.TEN_SEEDS
    target = re.search(r"^ten-seeds:.*\n((?:\t.*\n)+)", makefile, flags=re.M)[1]
    assert "learning_rate=1e-3,1e-4,1e-5" in target
    assert "task=no_learning,frozen_test,test_only" in target
    assert claims_page.TEN_SEED_CONDITIONS["fig3_learning_rate"] == (1e-3, 1e-4, 1e-5)
    assert claims_page.TEN_SEED_CONDITIONS["fig5_training_variants"] == (
        "no_learning", "frozen_test", "test_only")  # fmt: skip
