"""The readings study's outputs: readings.md and .csv, readings.png, sensitivity.png.

The report opens with the selection rule as it was committed before the study ran, then
ranks every reading run (not only the best) stage by stage, gives each fit-set claim's
pooled number and verdict with each seed's verdict, names each stage's choice by the
rule, and measures how much each factor moves the two numbers that decide most: the
timeout rate at learning rate 0 (Fig 5 A) and the test mean at 5e-5 (Fig 5 D).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from neuroarm.recording.atomic_files import write_text
from neuroarm.studies.common.drawn import drawn
from neuroarm.studies.common.experiments import published
from neuroarm.studies.common.reading_names import spec_reading
from neuroarm.studies.common.rules import rule_text
from neuroarm.studies.common.tables import markdown
from neuroarm.studies.common.verdicts import REPRODUCED, rules_text
from neuroarm.studies.readings import figures as readings_figures
from neuroarm.studies.readings.grouping import assign_studies, study_label
from neuroarm.studies.readings.holdout import holdout_frame
from neuroarm.studies.readings.holdout_report import holdout_section
from neuroarm.studies.readings.measure import STAGES, Reading, collect_readings
from neuroarm.studies.readings.measure import ranking as rank_readings
from neuroarm.task.schedule import TEST

FIT_CONDITIONS = {"timeouts_lr0": "fig5a_no_learning", "test_mean_lr5e-5": "fig3d_lr5e-5"}


def per_seed_metrics(reading: Reading) -> pd.DataFrame:
    """Per seed: % timeouts at lr 0 and the test mean [steps] at lr 5e-5, and the longest
    timeout of the two runs (``max_steps`` [steps], the bound of a mean)."""
    rows: dict[int, dict[str, float]] = {}
    for metric, name in FIT_CONDITIONS.items():
        condition = reading.conditions.get(name)
        if condition is None or condition.partial():
            continue
        for seed in condition.seeds:
            tasks = condition.tasks(seed)
            row = rows.setdefault(seed, {})
            row["max_steps"] = max(row.get("max_steps", 0), condition.max_steps)
            if metric == "timeouts_lr0":
                value = 100.0 * float(np.mean(tasks.steps >= condition.max_steps))
            else:
                value = float(tasks[tasks.phase == TEST].steps.mean())
            rows.setdefault(seed, {})[metric] = value
    return pd.DataFrame([{"seed": s, **m} for s, m in rows.items()])


def sensitivity_frame(readings: list[Reading], frame: pd.DataFrame) -> pd.DataFrame:
    """Rows for the sensitivity figure: study, factor, level, group, and the two metrics.

    ``frame``: the ranking with :func:`assign_studies`'s columns. Each study's screen
    places its readings by load and by geometry; its one-at-a-time readings (and the
    screen's choice, where each change starts) by the factor they change.
    """
    records: list[dict[str, Any]] = []
    keys = list(zip(frame.stage, frame.profile, frame.reading, strict=True))
    studies = map(study_label, frame["study map"], frame["study scaling"])
    label = dict(zip(keys, studies, strict=True))
    changed = dict(zip(keys, frame.changed, strict=True))
    bases: dict[str, str] = {}
    for key in keys:  # frame is best first: each study's first screen row is its choice
        if key[0] == "readings_screen":
            bases.setdefault(label[key], key[2])
    has_ofat = {label[k] for k in keys if k[0] == "readings_ofat"}
    for reading in readings:
        metrics = per_seed_metrics(reading)
        key = (reading.stage, reading.profile, reading.name)
        if metrics.empty or key not in label:
            continue
        study = label[key]
        ofat = f"one at a time around {bases.get(study)}"
        if reading.stage == "readings_screen":
            placements = [
                ("load (lines: geometry)", reading.levels["load"], reading.levels["geometry"]),
                ("geometry (lines: load)", reading.levels["geometry"], reading.levels["load"]),
            ]
            if study in has_ofat and reading.name == bases[study]:  # where each change starts
                placements.append((ofat, "none (the screen's cell)", "one at a time"))
        elif reading.stage == "readings_ofat":
            placements = [(ofat, changed[key] or "not one factor", "one at a time")]
        else:
            continue
        for factor, level, group in placements:
            for row in metrics.to_dict("records"):
                records.append({"study": study, "factor": factor, "level": level, "group": group,
                                "stage": reading.stage.removeprefix("readings_"),
                                "profile": reading.profile, **row})  # fmt: skip
    return pd.DataFrame(records)


def effect_sizes(frame: pd.DataFrame) -> pd.DataFrame:
    """Per factor: the range over its levels of each metric (levels averaged over the
    rest of the design and the seeds)."""
    rows = []
    for (study, factor), mine in frame.groupby(["study", "factor"], sort=False):
        means = mine.groupby("level")[list(FIT_CONDITIONS)].mean()
        rows.append(
            {
                "study": study,
                "factor": factor,
                "levels": len(means),
                "lr 0 timeouts: range [points]": means["timeouts_lr0"].max()
                - means["timeouts_lr0"].min(),
                "lr 5e-5 test mean: range [steps]": means["test_mean_lr5e-5"].max()
                - means["test_mean_lr5e-5"].min(),
            }
        )
    return pd.DataFrame(rows)


def _claim_columns(frame: pd.DataFrame, claim_ids: list[str]) -> pd.DataFrame:
    shown = frame[["reading", "target distance [m]", "seeds", "score", "tie-break"]].copy()
    for claim in claim_ids:
        shown[claim] = frame[f"{claim}: ours"] + " (" + frame[f"{claim}: verdict"] + ")"
    return shown


def _stage_section(stage: str, frame: pd.DataFrame, claim_ids: list[str]) -> list[str]:
    mine = frame[frame.stage == stage]
    if mine.empty:
        return [f"\n## {stage}\n", "Not run yet.\n"]
    lines: list[str] = []
    # each study (the network's input: map x scaling, assign_studies) is ranked apart
    for (input_map, scaling), runs in mine.groupby(["study map", "study scaling"], sort=True):
        lines += _study_section(stage, str(input_map), str(scaling), runs, claim_ids)
    return lines


def _study_section(
    stage: str, input_map: str, scaling: str, mine: pd.DataFrame, claim_ids: list[str]
) -> list[str]:
    best = mine.iloc[0]
    scale = mine.profile.iloc[0]
    study = study_label(input_map, scaling)
    lines = [f"\n## {stage}, {study} ({len(mine)} readings, {scale} scale)\n"]
    if (mine["claims measured"] < len(claim_ids)).any():
        lines.append(
            "Not complete: the rule chooses once every reading has all "
            f"{len(claim_ids)} claims measured (now: "
            + ", ".join(f"{r.reading} {r['claims measured']}" for _, r in mine.iterrows())
            + ")."
        )
    else:
        lines.append(
            f"Chosen by the rule: **{best.reading}**, score {best.score} of "
            f"{best['claims measured']} claims (tie-break {best['tie-break']:.3f})."
        )
    spec_name = spec_reading(input_map, scaling)
    spec = mine[mine.reading == spec_name]
    if not spec.empty:
        lines.append(
            f"The spec reading ({spec_name}) scores {spec.score.iloc[0]} "
            f"(tie-break {spec['tie-break'].iloc[0]:.3f})."
        )
    lines += ["", markdown(_claim_columns(mine, claim_ids))]
    if mine.seeds.max() > 1:  # with one seed the pooled verdict is that seed's
        seeds = mine[["reading", *[f"{c}: seeds" for c in claim_ids]]]
        lines += ["<details><summary>each seed's verdict</summary>\n", markdown(seeds)]
        lines.append("</details>")
    return lines


def report_markdown(
    frame: pd.DataFrame,
    effects: pd.DataFrame,
    claim_ids: list[str],
    margin: float,
    holdout: list[str],
) -> str:
    parts = [
        "# Which reading of the paper reproduces it?\n",
        "Every reading run, one row each, best first within each stage. `ours (verdict)` per "
        "fit-set claim, seeds pooled. Written by `make figures` from the run records in "
        "`runs/`.\n",
        rule_text("readings", "readings_rule.md"),
        "\n" + rule_text("readings", "readings_rescreen_rule.md"),
        "\n" + rules_text(margin),
    ]
    for stage in STAGES:
        parts += _stage_section(stage, frame, claim_ids)
    parts += holdout
    parts.append("\n## How much each factor moves the deciding numbers\n")
    if effects.empty:
        parts.append("Not run yet.\n")
    else:
        parts.append(
            "Range over a factor's levels of the Fig 5 A timeout rate (lr 0) and the Fig 5 D "
            "test mean (lr 5e-5), each level averaged over the other factor and the seeds "
            "(`sensitivity.png` shows each point with its 95% interval across seeds).\n"
        )
        ordered = effects.sort_values(
            ["study", "lr 5e-5 test mean: range [steps]"], ascending=[True, False]
        )
        parts.append(markdown(ordered))
    quick = frame[frame.stage != "readings_confirm"]
    parts.append("\n## Claim by claim (stages 1-2, quick scale)\n")
    if quick.empty:
        parts.append("Not run yet.")
    for (input_map, scaling), study in quick.groupby(["study map", "study scaling"], sort=True):
        parts.append(f"\n### {study_label(str(input_map), str(scaling))}\n")
        parts += claim_summary(study, claim_ids)
    return "\n".join(parts) + "\n"


def claim_summary(frame: pd.DataFrame, claim_ids: list[str]) -> list[str]:
    """One line per fit-set claim: which readings reproduce it, or which comes closest."""
    claims = {c["id"]: c for c in published()["claims"]}
    lines = []
    for claim_id in claim_ids:
        verdicts = frame[f"{claim_id}: verdict"]
        reproducing = frame.reading[verdicts == REPRODUCED].tolist()
        text = claims[claim_id]["text"]
        if reproducing:
            shown = ", ".join(reproducing[:4]) + (" ..." if len(reproducing) > 4 else "")
            lines.append(
                f"- {claim_id} ({text}): reproduced by {len(reproducing)} of {len(frame)} "
                f"readings ({shown})."
            )
            continue
        closest = _closest(frame, claim_id, claims[claim_id].get("value"))
        lines.append(f"- {claim_id} ({text}): reproduced by no reading; closest: {closest}.")
    return lines


def _closest(frame: pd.DataFrame, claim_id: str, published_value: float | None) -> str:
    """The reading whose value is nearest the published one (or the most timeouts)."""
    values = pd.to_numeric(frame[f"{claim_id}: ours"], errors="coerce")
    if values.isna().all():
        return "none measured"
    target = published_value if published_value is not None else 100.0  # timeout claims: %
    best = (values - target).abs().idxmin()
    return f"{frame.reading[best]} with {frame[f'{claim_id}: ours'][best]}"


def write(settings: Any, out: Path) -> list[Path]:
    """Write the readings report from ``settings.readings.results_root`` (none without one);
    return the files."""
    if settings.readings.results_root is None:
        return []
    readings = collect_readings(settings.readings.results_root)
    claim_ids = list(settings.readings.fit)
    frame = rank_readings(
        readings,
        published(),
        claim_ids,
        n_resamples=settings.n_resamples,
        seed=settings.seed,
        margin=settings.margin,
    )
    if frame.empty:
        return []
    holdout = holdout_frame(readings, settings)
    frame = pd.concat([frame, assign_studies(frame)], axis=1)
    sensitivity = sensitivity_frame(readings, frame)
    effects = effect_sizes(sensitivity) if not sensitivity.empty else pd.DataFrame()
    written = [
        write_text(out / "readings.csv", frame.to_csv(index=False)),
        write_text(
            out / "readings.md",
            report_markdown(
                frame, effects, claim_ids, settings.margin, holdout_section(frame, holdout)
            ),
        ),
    ]
    if not holdout.empty:
        written.append(write_text(out / "readings_holdout.csv", holdout.to_csv(index=False)))
    written += drawn(
        out, "readings", readings_figures.verdict_heatmap, frame, claim_ids, formats=("png",)
    )
    if not sensitivity.empty:
        claims = {c["id"]: c for c in published()["claims"]}
        published_value = claims["fig5d_test_mean"]["value"]
        written += drawn(out, "sensitivity", readings_figures.sensitivity, sensitivity,
                         published_value, formats=("png",))  # fmt: skip
    return written
