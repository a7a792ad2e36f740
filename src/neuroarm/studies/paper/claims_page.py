"""claims.md, the page of the claims rule's table: the line naming the reading and the
rules, the overall answer (:func:`~neuroarm.studies.paper.claim_table.overall`), the
ten-seed runs' progress (``claims_ten_seeds_rule.md``), then the table; before the rule
applies, one line saying what it waits for."""

from __future__ import annotations

import pandas as pd

from neuroarm.studies.common.tables import markdown
from neuroarm.studies.paper.claim_table import overall

RULE_PATH = "src/neuroarm/studies/paper/claims_rule.md"
AMENDMENTS = ("src/neuroarm/studies/paper/claims_no_interval_rule.md",
              "src/neuroarm/studies/paper/claims_ten_seeds_rule.md")  # fmt: skip
HEAD = "# Did the paper reproduce? Claim by claim"
NOT_APPLIED = "Not applied yet"  # opens the line claims.md holds before the rule applies


# ten_seeds_rule.md's runs: these conditions of Figs 3 and 5 at these seeds
TEN_SEEDS = (3, 4, 5, 6, 7, 8, 9)
TEN_SEED_CONDITIONS = {
    "fig3_learning_rate": (1e-3, 1e-4, 1e-5),
    "fig5_training_variants": ("no_learning", "frozen_test", "test_only"),
}
TEN_SEED_RUNS = len(TEN_SEEDS) * sum(map(len, TEN_SEED_CONDITIONS.values()))
TEN_SEEDS_OPENING = "Figs 3 and 5 at ten seeds"  # opens claims.md's line after the answer


def ten_seed_runs_in(study: dict) -> int:
    """How many of ``ten_seeds_rule.md``'s runs the collected ``study`` (experiment ->
    condition value -> its runs) holds finished."""
    found = 0
    for name, values in TEN_SEED_CONDITIONS.items():
        for value in values:
            runs = study.get(name, {}).get(value)
            done = runs.complete if runs else {}
            found += sum(bool(done.get(seed)) for seed in TEN_SEEDS)
    return found


def ten_seeds_line(finished: int) -> str:
    """What ``claims_ten_seeds_rule.md`` makes of the table: a result once all its runs
    are in, a state of progress before."""
    rule = "`src/neuroarm/studies/paper/claims_ten_seeds_rule.md`"
    if finished >= TEN_SEED_RUNS:
        return f"{TEN_SEEDS_OPENING}: all {TEN_SEED_RUNS} runs in ({rule})."
    return (f"{TEN_SEEDS_OPENING}: {finished} of {TEN_SEED_RUNS} runs in; until all "
            f"are, this table is a state of progress, not the result ({rule}).")  # fmt: skip


def _under(reading: str | None) -> str:
    return f"Under reading `{reading}`." if reading else "Over every run."


def markdown_text(
    claim_rows: pd.DataFrame, reading: str | None, ten_seeds: int | None = None
) -> str:
    """claims.md: the overall answer, then the claim table (``claims_rule.md``);
    ``ten_seeds``, for the default reading, how many ten-seed runs are in
    (:func:`ten_seeds_line`)."""
    progress = [ten_seeds_line(ten_seeds), ""] if ten_seeds is not None else []
    return "\n".join([
        HEAD, "", f"{_under(reading)} By `{RULE_PATH}` (amended by "
        + " and ".join(f"`{path}`" for path in AMENDMENTS)
        + "), each committed before it was first applied; each number's own verdict is "
        "in `comparison.md`.", "",
        overall(claim_rows), "", *progress,
        "Two questions, never merged: does our value hold (from the numbers' verdicts), "
        "and is the paper's value a plausible draw of our method (each number's "
        "prediction interval at 1 - 0.05/m for a claim of m numbers).", "",
        markdown(claim_rows),
    ])  # fmt: skip


def waiting_markdown(finished_runs: int, expected_runs: int, reading: str | None) -> str:
    """claims.md before the rule applies: what it waits for."""
    return "\n".join([
        HEAD, "", f"{_under(reading)} {NOT_APPLIED}: `{RULE_PATH}` applies to the "
        "comparison as regenerated once the causes study has all its runs "
        f"({finished_runs} of {expected_runs} finished).", "",
    ])  # fmt: skip
