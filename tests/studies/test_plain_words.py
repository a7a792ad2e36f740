"""The README's plain-language summary, on comparison rows written by hand."""

import pandas as pd
import pytest

from neuroarm.studies.paper.plain_words import (
    DIVERGES,
    INSIDE,
    OUTSIDE,
    UNINFORMATIVE_WORDS,
    reading_line,
    reason,
    seed_count,
    summary_lines,
)

CLAIMS = {
    "fewer_tasks_2500": "2500 neurons complete 10-15% fewer tasks than 5000",
    "lr_1e-3_steps": "learning rate 1e-3: about 1400 steps per task",
    "speedup_5_6_9": "tasks complete ~15% faster in test",
}


def row(id_, where, quantity, published, ours, verdict, seeds="", spread=None, prediction=""):
    return {"id": id_, "where": where, "quantity": quantity, "published": published,
            "ours": ours, "verdict": verdict, "seeds": seeds, "spread": spread,
            "prediction": prediction}  # fmt: skip


def table1(verdicts, prediction="plausible draw (1-2, n=3)"):
    names = ["mean test [steps]", "mean training [steps]", "test 95% CI [steps]",
             "training 95% CI [steps]", "t-test p"]  # fmt: skip
    published = ["757.3", "714.1", "743.9-770.7", "671.5-756.6", ">0.05"]
    return [row(f"table1_4_{i}", "Table 1, 4 targets", q, p, "1.0", verdict,
                "1/3 reproduced; s0: ...", "702.9 ± 212.0", prediction)
            for i, (q, p, verdict)
            in enumerate(zip(names, published, verdicts, strict=True))]  # fmt: skip


@pytest.mark.parametrize(
    ("seeds", "n"), [("2/6 reproduced; s0: x", 6), ("10/10 reproduced; s0: y", 10), ("", 1),
                     (float("nan"), 1)],
)  # fmt: skip
def test_the_seeds_a_row_pools(seeds, n):
    assert seed_count(seeds) == n


@pytest.mark.parametrize(
    ("verdict", "prediction", "expected"),
    [
        ("reproduced", "not a plausible draw (1-2, n=3)", ""),  # reproduced: no reason at all
        ("not reproduced", "not a plausible draw (1-2, n=3)", OUTSIDE),
        ("not reproduced", "plausible draw (1-2, n=3)", INSIDE),
        ("direction only", "plausible draw (1-2, n=3)", INSIDE),
        ("seeds disagree", "not a plausible draw (1-2, n=3)", OUTSIDE),
        ("not reproduced", "uninformative (3 seeds) (1-2000, n=3)", UNINFORMATIVE_WORDS),
        ("not reproduced", "", ""),  # no interval: no clause
        ("diverged", "", DIVERGES),
        ("not run yet", "not a plausible draw (1-2, n=3)", ""),
    ],
)
def test_the_reason_clause_by_hand(verdict, prediction, expected):
    assert (
        reason(pd.Series(row("x", "w", "q", "1", "2", verdict, prediction=prediction))) == expected
    )


def test_one_claim_one_line_in_words():
    frame = pd.DataFrame([
        row("fewer_tasks_2500", "text on Fig 2", "fewer tasks completed [%]", "10-15", "-0.6",
            "not reproduced", "0/10 reproduced; s0: ...", "-0.7 ± 2.3",
            "not a plausible draw (-6.0-4.6, n=10)"),
        row("lr_1e-3_steps", "text on Fig 3", "mean steps per task", "~1400.0",
            "test task 807, step 1920 (3 diverged)", "diverged"),
    ])  # fmt: skip
    assert summary_lines(frame, CLAIMS) == [
        "- **Fig 2**, 2500 neurons complete 10-15% fewer tasks than 5000: ours -0.7 ± 2.3% "
        f"(10 seeds): not reproduced; {OUTSIDE}.",
        "- **Fig 3**, learning rate 1e-3: about 1400 steps per task: ours diverged (test task "
        f"807, step 1920 (3 diverged)): not measurable; {DIVERGES}.",
    ]


def test_table_1s_five_numbers_are_one_claim_reproduced_only_if_all_are():
    every = summary_lines(pd.DataFrame(table1(["reproduced"] * 5)), CLAIMS)
    assert every == [
        "- **Table 1, 4 targets**: the paper mean test 757.3 and training 714.1 steps, t-test p "
        ">0.05; ours test 702.9 ± 212.0 steps (3 seeds), training 702.9 ± 212.0 steps (3 "
        "seeds): reproduced."
    ]
    four = summary_lines(pd.DataFrame(table1(["reproduced"] * 4 + ["not reproduced"])), CLAIMS)
    assert four[0].endswith(
        ": 4 of 5 numbers reproduced; the paper's values within what another draw of targets "
        "and network gives."
    )
    outside = table1(["not reproduced"] * 5, prediction="not a plausible draw (1-2, n=3)")
    line = summary_lines(pd.DataFrame(outside), CLAIMS)[0]
    assert line.endswith(
        ": 0 of 5 numbers reproduced; the paper's mean test, mean training, test 95% CI, "
        "training 95% CI, t-test p further from ours than another draw of targets and network "
        "goes."
    )


def test_the_reading_line_says_when_the_input_was_the_clipped_one():
    assert reading_line("best_fit", "gravity x4 / mid / scaling calibrate") == (
        "Reading `best_fit` (gravity x4 / mid), input map sct, input scaling calibrate (the "
        "clipped input, constant within a few tasks: see the input scaling below):\n"
    )
    assert reading_line("best_fit", "gravity x4 / tight / scaling joint_range / map tfww") == (
        "Reading `best_fit` (gravity x4 / tight), input map tfww, input scaling joint_range:\n"
    )
    # a name without a scaling part is under the default one, joint_range
    assert reading_line("spec", "gravity x4 / spec") == (
        "Reading `spec` (gravity x4 / spec), input map sct, input scaling joint_range:\n"
    )


def test_a_line_says_what_the_clipped_input_gave_where_it_differs():
    now = pd.DataFrame(table1(["reproduced"] * 5))
    lines = summary_lines(now, CLAIMS, earlier=pd.DataFrame(table1(["not reproduced"] * 5)))
    assert lines[0].endswith(": reproduced. Under the clipped input: 0 of 5 numbers reproduced.")
    # judged alike on both inputs: nothing added
    same = summary_lines(now, CLAIMS, earlier=pd.DataFrame(table1(["reproduced"] * 5)))
    assert same == summary_lines(now, CLAIMS)
    # numbers the earlier input has not judged (another id): nothing added
    other = pd.DataFrame(table1(["not reproduced"] * 5)).assign(id=lambda f: f.id + "_x")
    assert summary_lines(now, CLAIMS, earlier=other) == summary_lines(now, CLAIMS)
    one = pd.DataFrame([row("lr_1e-3_steps", "Fig 3", "steps [steps]", "1400", "900",
                            "not reproduced")])  # fmt: skip
    before = one.assign(verdict="diverged")
    assert summary_lines(one, CLAIMS, earlier=before)[0].endswith(
        ": not reproduced. Under the clipped input: not measurable."
    )


def test_a_claim_not_run_yet_says_so_in_words():
    lines = summary_lines(pd.DataFrame(table1(["not run yet"] * 5)), CLAIMS)
    assert lines[0] == (
        "- **Table 1, 4 targets**: the paper mean test 757.3 and training 714.1 steps, "
        "t-test p >0.05; ours not run yet."
    )
    one = pd.DataFrame([row("lr_1e-3_steps", "Fig 3", "steps [steps]", "1400", "nan",
                            "not run yet")])  # fmt: skip
    assert summary_lines(one, CLAIMS)[0] == (
        "- **Fig 3**, learning rate 1e-3: about 1400 steps per task: ours not run yet."
    )
    # one speed-up count not run: its number says so, the claim is judged on the rest
    speedups = pd.DataFrame([
        row("speedup_5_6_9_5", "Fig 4 / Table 1", "speed-up [%], 5 targets", "~15", "20",
            "reproduced", "3/3 reproduced; s0: r", "20.0 ± 1.0"),
        row("speedup_5_6_9_6", "Fig 4 / Table 1", "speed-up [%], 6 targets", "~15", "nan",
            "not run yet"),
    ])  # fmt: skip
    assert summary_lines(speedups, CLAIMS)[0] == (
        "- **Fig 4 / Table 1**, tasks complete ~15% faster in test: ours 5 targets 20.0 ± "
        "1.0% (3 seeds), 6 targets not run yet: 1 of 2 numbers reproduced."
    )
