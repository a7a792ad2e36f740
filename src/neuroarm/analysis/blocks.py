"""Generated blocks: every number in README.md and docs/ comes from a generated file.

A block is a region of a Markdown file between

    <!-- block: NAME -->
    ...
    <!-- end block -->

whose text :data:`BLOCKS` ``[NAME]`` computes from generated files only (paper_figures/,
the committed run records, benchmarks/results/). ``make figures`` rewrites every block
(:func:`refresh`); ``tests/test_docs.py`` fails while any block differs from what its
files give (:func:`stale`), so a number in the prose cannot outlive its source.
"""

from __future__ import annotations

import json
import re
from collections.abc import Callable
from pathlib import Path

import pandas as pd
from omegaconf import OmegaConf

from neuroarm.analysis import pretraining
from neuroarm.analysis.readings import SPEC_LEVELS, map_of_reading

ROOT = Path(__file__).resolve().parents[3]
FIGURES = ROOT / "paper_figures"
RUNS = ROOT / "runs"
PATTERN = re.compile(r"(<!-- block: (?P<name>[\w-]+) -->\n)(?P<body>.*?)(<!-- end block -->)", re.S)


def reading_folders(root: Path) -> dict[str, str]:
    """Which paper_figures folder holds each paper reading's comparison, from
    conf/analysis.yaml's ``paper_readings``: the first writes paper_figures/ itself, each
    other ``reading_<key>/`` (as :mod:`neuroarm.analysis.paper` writes them)."""
    keys = list(OmegaConf.load(root / "conf" / "analysis.yaml").paper_readings)
    return {key: "" if i == 0 else f"reading_{key}" for i, key in enumerate(keys)}


VERDICT_ORDER = ("reproduced", "seeds disagree", "direction only", "not reproduced",
                 "diverged", "not run yet")  # fmt: skip


def _verdicts(root: Path) -> str:
    """Verdict counts of the 43 published numbers, per reading with a comparison, and
    how many of the judged numbers rest on one seed (a row without per-seed verdicts:
    ``comparison.csv``'s ``seeds`` is filled where a condition has several seeds)."""
    lines = ["| reading | " + " | ".join(VERDICT_ORDER) + " | partial or other | on one seed |",
             "|---" * (len(VERDICT_ORDER) + 3) + "|"]  # fmt: skip
    for key, folder in reading_folders(root).items():
        path = root / "paper_figures" / folder / "comparison.csv"
        if not path.exists():
            continue
        frame = pd.read_csv(path)
        verdicts = frame.verdict.fillna("")
        counts = verdicts.value_counts()
        other = int(len(verdicts) - counts.reindex(VERDICT_ORDER).fillna(0).sum())
        judged = ~verdicts.isin(["not run yet", ""]) & ~verdicts.str.startswith("partial")
        one_seed = int((judged & frame.seeds.fillna("").eq("")).sum())
        cells = [str(int(counts.get(v, 0))) for v in VERDICT_ORDER]
        lines.append(f"| `{key}` | " + " | ".join(cells) + f" | {other} | {one_seed} |")
    return "\n".join(lines) + "\n"


def _input_map(root: Path) -> str:
    """The input-map rule's pooled verdicts (paper_figures/input_map.csv)."""
    path = root / "paper_figures" / "input_map.csv"
    frame = pd.read_csv(path) if path.exists() and path.stat().st_size > 1 else pd.DataFrame()
    if frame.empty:
        return "The input-map comparison has no complete pair yet.\n"
    from neuroarm.analysis.input_map import judgements

    pooled = judgements(frame)
    pooled = pooled[pooled.scope == "all pairs"].set_index("number")
    parts = []
    for number, label in (
        ("test_mean", "test mean"),
        ("train_mean", "training mean"),
        ("test_reach", "test reach rate"),
        ("train_reach", "training reach rate"),
    ):
        row = pooled.loc[number]
        scale, unit = (100, "%") if number.endswith("mean") else (1, " points")
        parts.append(f"{label} {scale * row['mean']:+.1f}{unit} (95% CI {scale * row.low:+.1f} "
                     f"to {scale * row.high:+.1f}; {row.verdict})")  # fmt: skip
    n = int(pooled.loc["test_mean"].n)
    return f"Over {n} pairs (of 18), sct against tfww: " + ", ".join(parts) + ".\n"


def _learning(root: Path) -> str:
    """Fig 4's paper-style and matched speed-ups and the split's rest, per reading."""
    path = root / "paper_figures" / "learning.csv"
    if not path.exists():
        return "Not run yet.\n"
    frame = pd.read_csv(path)
    fig4 = frame[frame.experiment == "fig4_target_count"]
    lines = ["| reading | runs | paper-style speed-up [%] | matched speed-up [%] | rest [%] |",
             "|---|---|---|---|---|"]  # fmt: skip
    for _, row in fig4.iterrows():
        cells = [
            row["paper-style speed-up [%]"],
            row["matched speed-up [%]"],
            row["split: rest [%]"],
        ]
        lines.append(f"| {row.reading} | {row.runs} | " + " | ".join(map(str, cells)) + " |")
    return "\n".join(lines) + "\n"


def _default_run(root: Path) -> str:
    """Wall time and step time of the default run's record (seed 0, best fit, sct)."""
    runs = sorted((root / "runs" / "fig2_ensemble_size").glob("*n5000x5_lr5e-05_t3_s0_*"))
    for run_dir in runs:
        meta = json.loads((run_dir / "metadata.json").read_text())
        if meta.get("input_map") == "sct" and meta.get("status") == "complete":
            config = (run_dir / "config.yaml").read_text()
            if "perturbation: 0.4" not in config:  # the best fit's mid region
                continue
            return (
                f"{meta['n_tasks']} tasks in {meta['wall_s'] / 60:.1f} min "
                f"({meta['ms_per_step']:.3f} ms per step, {meta['threads']} threads; "
                f"`runs/fig2_ensemble_size/{run_dir.name}`).\n"
            )
    return "No record of the default run yet.\n"


def _follow_on(root: Path) -> str:
    """The follow-on study's answers: what matters for a target set, which pre-training
    helps (from target_sets_summary.csv and pretraining.csv)."""
    figures = root / "paper_figures"
    lines = []
    summary = figures / "target_sets_summary.csv"
    frame = pd.read_csv(summary) if summary.exists() else pd.DataFrame()
    if frame.empty:
        lines.append("- Target sets: not judged yet (the study judges once all its runs are in).")
    for row in frame.itertuples():
        lines.append(f"- Target sets, {row.outcome}: held-out R^2 {row.held_out_r2:.2f} "
                     f"(permutation p {row.baseline_p:.3f}); matters: {row.matters}.")  # fmt: skip
    path = figures / "pretraining.csv"
    pre = pd.read_csv(path) if path.exists() and path.stat().st_size > 1 else pd.DataFrame()
    if pre.empty:
        lines.append("- Pre-training: not run yet.")
    for outcome, rows in pre.groupby("outcome", sort=False) if not pre.empty else ():
        lines.append(_pretraining_sentence(outcome, rows))
    path = figures / "machine_check.csv"
    check = pd.read_csv(path) if path.exists() and path.stat().st_size > 1 else pd.DataFrame()
    if not check.empty:
        lines.append(_machine_check_sentence(check))
    elif not pre.empty:
        lines.append(f"- The machines' part (`{MACHINE_RULE}`): not run yet.")
    return "\n".join(lines) + "\n"


def _machine_check_sentence(check: pd.DataFrame) -> str:
    """machine_check.csv in a sentence: the cyclic reruns against the records per outcome."""
    reruns, records = check["reruns' CPU"].iloc[0], check["records' CPU"].iloc[0]
    parts = "; ".join(
        f"{PRETRAINING_OUTCOMES.get(r.outcome, r.outcome)} {r['mean difference']:+.1f} "
        f"[{r.low:+.1f}, {r.high:+.1f}], sd {r.sd:.1f} ({r.seeds} seeds, {r.verdict})"
        for _, r in check.iterrows()
    )
    return (f"- The machines' part (`{MACHINE_RULE}`): cyclic "
            f"training again on {reruns} against its records on {records}: {parts}.")  # fmt: skip


MACHINE_RULE = "src/neuroarm/data/machine_check_rule.md"
PRETRAINING_OUTCOMES = {"test_mean": "test mean [steps]", "test_reach": "test reach rate [points]"}


def _pretraining_sentence(outcome: str, rows: pd.DataFrame) -> str:
    """One outcome of pretraining.csv in a sentence: each strategy's paired difference
    from cyclic training with its 95% CI and seeds, then what the rule says of them."""
    differences = "; ".join(
        f"{r.strategy} {r['mean difference']:+.1f} [{r.low:+.1f}, {r.high:+.1f}] ({r.seeds} seeds)"
        for _, r in rows.iterrows()
    )
    if (rows.verdict == pretraining.NOT_JUDGED).all():
        runs = pretraining.EXPECTED_SEEDS * (1 + len(pretraining.STRATEGIES))
        judged = f"{pretraining.NOT_JUDGED} (the rule judges once all {runs} runs are in)"
    else:
        groups = rows.groupby("verdict", sort=True).strategy.agg(", ".join)
        judged = "; ".join(f"{verdict}: {names}" for verdict, names in groups.items())
    label = PRETRAINING_OUTCOMES.get(outcome, outcome)
    return f"- Pre-training against cyclic training, {label}: {differences}. By the rule, {judged}."


def _holdout(root: Path) -> str:
    """The hold-out's 13 numbers reproduced: on seed 0 (the readings study's hold-out runs,
    which chose the default on the earlier map) and pooled over the grid's seeds, for
    every paper reading (the reference's map and the earlier one)."""
    figures = root / "paper_figures"
    seed0 = pd.read_csv(figures / "readings_holdout.csv")
    names = [c.removesuffix(": verdict") for c in seed0.columns if c.endswith(": verdict")]
    first = ", ".join(
        f"{name} {int((seed0[f'{name}: verdict'] == 'reproduced').sum())} of {len(seed0)}"
        for name in names
    )
    pooled = []
    folders = reading_folders(root)
    for key, folder in folders.items():
        path = figures / folder / "comparison.csv"
        if path.exists():
            rows = pd.read_csv(path)
            held = rows[rows["set"] == "hold-out"]
            seeds = held.seeds.str.extract(r"/(\d+) reproduced")[0].dropna().astype(int).max()
            pooled.append(f"`{key}` {int((held.verdict == 'reproduced').sum())} of {len(held)} "
                          f"({seeds} seeds)")  # fmt: skip
    return (f"Seed 0 alone: {first}. Pooled over the seeds, with the seeds rule: "
            + ", ".join(pooled) + ".\n")  # fmt: skip


def _default_reading(root: Path) -> str:
    """The default-reading rule on seeds 3-9: each reading's score and the decision
    (from default_reading.csv)."""
    path = root / "paper_figures" / "default_reading.csv"
    if not path.exists():
        return "Seeds 3-9: not run yet.\n"
    frame = pd.read_csv(path)
    scores = ", ".join(
        f"`{row.reading}` {row.score} of {row.numbers} ({row.finished} of {row.runs} runs)"
        for row in frame.itertuples()
    )
    return f"Seeds 3-9: {scores}; {frame.decision.iloc[0]}.\n"


def _prediction(root: Path) -> str:
    """The prediction column of each comparison of a reading on the reference's input map
    (prediction_rule.md) in a line: how many published values lie inside the method's 95%
    prediction interval, and which lie outside it, with the seeds the interval rests on."""
    figures = root / "paper_figures"
    names = OmegaConf.load(root / "conf" / "analysis.yaml").paper_readings
    lines = []
    for key, folder in reading_folders(root).items():
        path = figures / folder / "comparison.csv"
        if map_of_reading(names[key]) != SPEC_LEVELS["map"] or not path.exists():
            continue
        rows = pd.read_csv(path)
        column = rows.prediction.fillna("")
        judged = rows[column.str.match(r"(inside|outside) \(")]
        if judged.empty:
            lines.append(f"- `{key}`: no number has a prediction interval yet.")
            continue
        seeds = judged.prediction.str.extract(r"n=(\d+)")[0].astype(int)
        outside = judged[judged.prediction.str.startswith("outside")]
        named = "; ".join(
            f"{r.where}: {r.quantity}, published {r.published}, "
            f"interval {r.prediction.removeprefix('outside (').removesuffix(')')}"
            for r in outside.itertuples()
        )
        lines.append(
            f"- `{key}`: inside for {len(judged) - len(outside)} of the {len(judged)} numbers "
            f"with an interval ({seeds.min()}-{seeds.max()} seeds)"
            + (f"; outside: {named}." if named else "; none outside.")
        )
    return "\n".join(lines) + "\n" if lines else "No comparison yet.\n"


BLOCKS: dict[str, Callable[[Path], str]] = {
    "verdicts": _verdicts,
    "input-map": _input_map,
    "learning": _learning,
    "default-run": _default_run,
    "follow-on": _follow_on,
    "holdout": _holdout,
    "default-reading": _default_reading,
    "prediction": _prediction,
}


def rendered(text: str, root: Path = ROOT) -> str:
    """``text`` with every block's body computed anew."""

    def body(match: re.Match) -> str:
        name = match["name"]
        if name not in BLOCKS:
            raise KeyError(f"unknown generated block {name!r}; known: {sorted(BLOCKS)}")
        return match[1] + BLOCKS[name](root) + match[4]

    return PATTERN.sub(body, text)


def stale(path: Path, root: Path = ROOT) -> list[str]:
    """The names of the blocks of ``path`` whose text is not what their files give."""
    text = path.read_text()
    fresh = rendered(text, root)
    old = {m["name"]: m["body"] for m in PATTERN.finditer(text)}
    new = {m["name"]: m["body"] for m in PATTERN.finditer(fresh)}
    return [name for name in old if old[name] != new[name]]


def documents(root: Path = ROOT) -> list[Path]:
    """README.md and every Markdown page of docs/."""
    return [root / "README.md", *sorted((root / "docs").rglob("*.md"))]


def refresh(root: Path = ROOT) -> list[Path]:
    """Rewrite every block of every document; return the files that changed."""
    changed = []
    for path in documents(root):
        text = path.read_text()
        fresh = rendered(text, root)
        if fresh != text:
            path.write_text(fresh)
            changed.append(path)
    return changed
