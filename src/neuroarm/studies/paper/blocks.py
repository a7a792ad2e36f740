"""The README's and docs' generated blocks on the paper's claims: the verdicts, the
input map, the learning split, the default run, the hold-out, the default reading on new
seeds, the prediction column and the variance components (:mod:`neuroarm.studies.common.blocks`
lists them; each computes its text from paper_figures/, conf/ and the run records)."""

from __future__ import annotations

import json
from pathlib import Path

import pandas as pd
from omegaconf import OmegaConf

from neuroarm.config.compose import compose
from neuroarm.studies.common import verdicts as v
from neuroarm.studies.readings.names import SPEC_LEVELS, map_of_reading
from neuroarm.studies.variance.measure import NETWORK, TARGETS, components, paper_half_width
from neuroarm.studies.variance.report import EXPECTED, complete_readings, design_counts


def reading_folders(root: Path) -> dict[str, str]:
    """Which paper_figures folder holds each paper reading's comparison, from
    conf/analysis.yaml's ``paper_readings``: the first writes paper_figures/ itself, each
    other ``reading_<key>/`` (as :mod:`neuroarm.studies.paper.outputs` writes them)."""
    keys = list(OmegaConf.load(root / "conf" / "analysis.yaml").paper_readings)
    return {key: "" if i == 0 else f"reading_{key}" for i, key in enumerate(keys)}


VERDICT_ORDER = (v.REPRODUCED, v.SEEDS_DISAGREE, v.DIRECTION, v.NOT_REPRODUCED, v.DIVERGED,
                 v.NOT_RUN)  # fmt: skip


def verdicts(root: Path) -> str:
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
        judged = ~verdicts.isin([v.NOT_RUN, ""]) & ~verdicts.str.startswith("partial")
        one_seed = int((judged & frame.seeds.fillna("").eq("")).sum())
        cells = [str(int(counts.get(verdict, 0))) for verdict in VERDICT_ORDER]
        lines.append(f"| `{key}` | " + " | ".join(cells) + f" | {other} | {one_seed} |")
    return "\n".join(lines) + "\n"


def input_map(root: Path) -> str:
    """The input-map rule's pooled verdicts (paper_figures/input_map.csv)."""
    path = root / "paper_figures" / "input_map.csv"
    frame = pd.read_csv(path) if path.exists() and path.stat().st_size > 1 else pd.DataFrame()
    if frame.empty:
        return "The input-map comparison has no complete pair yet.\n"
    from neuroarm.studies.input_map.measure import judgements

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


def learning(root: Path) -> str:
    """Fig 4's paper-style and matched speed-ups and the split's rest, per reading on the
    reference's input map (learning.md has the earlier map's too)."""
    path = root / "paper_figures" / "learning.csv"
    if not path.exists():
        return "Not run yet.\n"
    frame = pd.read_csv(path)
    reference_map = frame.reading.map(map_of_reading) == SPEC_LEVELS["map"]
    fig4 = frame[(frame.experiment == "fig4_target_count") & reference_map]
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


def default_run(root: Path) -> str:
    """Wall time and step time of the default config's committed record (Fig 2's 5000
    neurons at seed 0 is the default config), found by its digest."""
    cfg = compose("+experiment=fig2_ensemble_size", "n_neurons=5000", "seed=0")
    run_dir = root / "runs" / cfg.experiment_name / cfg.run_name
    if not (run_dir / "metadata.json").exists():
        return "No record of the default run yet.\n"
    meta = json.loads((run_dir / "metadata.json").read_text())
    if meta.get("status") != "complete":
        return f"No finished record of the default run yet (`{run_dir.relative_to(root)}`).\n"
    saturation = meta.get("input_saturation", {})
    clipped = (f", input clipped on {100 * saturation['input_clipped_fraction']:.1f}% of steps"
               if "input_clipped_fraction" in saturation else "")  # fmt: skip
    threads = f"{meta['threads']} thread" + ("s" if meta["threads"] != 1 else "")
    return (
        f"{meta['n_tasks']} tasks in {meta['wall_s'] / 60:.1f} min "
        f"({meta['ms_per_step']:.3f} ms per step, {threads}{clipped}; "
        f"`runs/fig2_ensemble_size/{run_dir.name}`).\n"
    )


def holdout(root: Path) -> str:
    """The hold-out's 13 numbers reproduced: on seed 0 (the readings study's hold-out runs,
    which chose the default on the earlier map) and pooled over the grid's seeds, for
    every paper reading (the reference's map and the earlier one)."""
    figures = root / "paper_figures"
    seed0 = pd.read_csv(figures / "readings_holdout.csv")
    names = [c.removesuffix(": verdict") for c in seed0.columns if c.endswith(": verdict")]
    first = ", ".join(
        f"{name} {int((seed0[f'{name}: verdict'] == v.REPRODUCED).sum())} of {len(seed0)}"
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
            pooled.append(f"`{key}` {int((held.verdict == v.REPRODUCED).sum())} of {len(held)} "
                          f"({seeds} seeds)")  # fmt: skip
    return (f"Seed 0 alone: {first}. Pooled over the seeds, with the seeds rule: "
            + ", ".join(pooled) + ".\n")  # fmt: skip


def default_reading(root: Path) -> str:
    """The default-reading rule on seeds 3-9 under each input scaling: each reading's
    score and the decision (from default_reading.csv)."""
    path = root / "paper_figures" / "default_reading.csv"
    if not path.exists():
        return "Seeds 3-9: not run yet.\n"
    frame = pd.read_csv(path)
    lines = []
    for scaling, rows in frame.groupby("scaling", sort=False):
        scores = ", ".join(
            f"`{row.reading}` {row.score} of {row.numbers} ({row.finished} of {row.runs} runs)"
            for row in rows.itertuples()
        )
        lines.append(f"- `{scaling}`, seeds 3-9: {scores}; {rows.decision.iloc[0]}.")
    return "\n".join(lines) + "\n"


def prediction(root: Path) -> str:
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


VARIANCE_NUMBERS = {"test_mean": "test mean", "train_mean": "training mean"}


def variance(root: Path) -> str:
    """The variance components (variance_rule.md) per reading, from variance.csv's runs:
    for each number the ratio s2_targets / s2_network with its 95% F interval, the
    targets' share and the rule's verdict, and one new draw's sd against the paper's mean
    Table 1 CI half-width; a reading whose designs are not complete is counted, not judged."""
    path = root / "paper_figures" / "variance.csv"
    frame = pd.read_csv(path) if path.exists() and path.stat().st_size > 1 else pd.DataFrame()
    if frame.empty:
        return "Variance components: not run yet.\n"
    keys = {name: key for key, name in OmegaConf.load(root / "conf" / "analysis.yaml")
            .paper_readings.items()}  # fmt: skip
    counts, half = design_counts(frame), paper_half_width()
    complete, found = complete_readings(counts), components(frame)
    lines = []
    for name in sorted({reading for reading, _ in counts}):
        label = f"`{keys.get(name, name)}`"
        runs = ", ".join(f"{design} {counts[name, design]} of {EXPECTED}"
                         for design in (NETWORK, TARGETS))  # fmt: skip
        if name not in complete:
            lines.append(f"- {label}: {runs}; judged once both designs are complete.")
            continue
        parts = [
            f"{VARIANCE_NUMBERS[c.number]}: s2 targets / s2 network {c.ratio.value:.2f} "
            f"[{c.ratio.low:.2f}, {c.ratio.high:.2f}], targets' share {c.share_targets:.2f}, "
            f"{c.verdict}; one new draw's sd {c.draw_sd:.0f} steps, "
            f"{c.draw_sd / half:.1f} x the paper's mean CI half-width ({half:.1f} steps)"
            for c in found
            if c.reading == name
        ]
        lines.append(f"- {label} ({runs}): " + "; ".join(parts) + ".")
    return "\n".join(lines) + "\n"
