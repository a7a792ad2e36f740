"""The paper's outputs: Figs 1-5 and their learning curves, Table 1, comparison.md|csv
(each for every reading of ``settings.paper_readings``), and steps_vs_distance.png|csv."""

from __future__ import annotations

import logging
from pathlib import Path

import pandas as pd

from neuroarm.config.compose import compose
from neuroarm.recording.atomic_files import write_text
from neuroarm.recording.listing import find_runs
from neuroarm.studies.causes import claims
from neuroarm.studies.causes.measure import EXPECTED_RUNS
from neuroarm.studies.common.claim_sets import holdout_ids
from neuroarm.studies.common.comparison import Comparison
from neuroarm.studies.common.drawn import drawn
from neuroarm.studies.common.experiments import (
    EXPERIMENTS,
    UNPAIRED,
    ConditionRuns,
    collect,
    collect_unpaired,
    condition_label,
    published,
)
from neuroarm.studies.common.labels import with_map
from neuroarm.studies.common.reading_names import (
    factors_of_reading,
    map_of_reading,
    scaling_of_reading,
    under_reading,
)
from neuroarm.studies.common.settings import AnalysisSettings
from neuroarm.studies.paper import against, claim_table, claims_page
from neuroarm.studies.paper.geometry import distance_frame, explained
from neuroarm.studies.paper.report import (
    RUNS_FILE,
    comparison_markdown,
    runs_markdown,
    write_table1,
)
from neuroarm.viz import block_diagram, curves, figures, histograms

log = logging.getLogger(__name__)


class NoRuns(RuntimeError):
    """There are no runs to report on, and a report is already stored."""


def write(settings: AnalysisSettings, out: Path) -> list[Path]:
    """Every output of the paper into ``out`` (refused, :class:`NoRuns`, if there is no
    run of the paper's experiments and a report is already stored)."""
    _refuse_an_empty_report(settings)
    return _paper_outputs(settings, out)


def _refuse_an_empty_report(settings: AnalysisSettings) -> None:
    runs = find_runs(settings.results_root)
    names = {exp.name for exp in EXPERIMENTS}
    n_runs = int(runs.experiment.isin(names).sum()) if not runs.empty else 0
    log.info("found %d runs of the paper's experiments under %s", n_runs, settings.results_root)
    stored = settings.out_dir / "comparison.md"
    if n_runs == 0 and stored.exists() and not settings.replace_with_empty:
        raise NoRuns(
            f"no runs of the paper's experiments under {settings.results_root}: not "
            f"replacing the stored report {stored} and its figures with empty ones "
            "(replace_with_empty=true does; "
            "outputs=[readings] writes the readings report alone)"
        )


def _paper_outputs(settings: AnalysisSettings, out: Path) -> list[Path]:
    """Figs 1-5, Table 1 and the comparison for each of ``settings.paper_readings`` (its
    runs only), the first into ``out``, every other into ``out/reading_<key>/``; the first
    comparison.md also gives every reading's verdict counts."""
    if not settings.paper_readings:
        return _outputs_of(settings, collect(settings.results_root), out, {}, None)[0]
    studies = {
        key: {
            **collect(settings.results_root, keep=under_reading(name)),
            UNPAIRED.name: collect_unpaired(settings.results_root, keep=under_reading(name)),
        }
        for key, name in settings.paper_readings.items()
    }
    (main, _), *others = settings.paper_readings.items()
    written, counts = _geometry_outputs(settings, out), {}
    causes = claims.gather(settings)  # the cause column: the default reading's alone
    for key, name in others:
        if any(studies[key][exp.name] for exp in EXPERIMENTS):
            where = out / f"reading_{key}"
            files, counts[name] = _outputs_of(settings, studies[key], where, {}, name,
                                              causes, main=False)  # fmt: skip
            written += files
    main_name = settings.paper_readings[main]
    return written + _outputs_of(settings, studies[main], out, counts, main_name, causes)[0]


def _label(reading: str | None, load_per_panel: bool = False) -> str:
    """A figure's line naming its reading, input map and input scaling ("every run"
    where the runs are not split by reading). ``load_per_panel``: for a figure whose
    panels vary the load, the reading's own load (its first factor) is left out:
    "reading gravity x4 / mid, ..." -> "reading (load per panel) / mid, ..."."""
    if reading is None:
        return "every run"
    factors = factors_of_reading(reading).split(" / ")
    if load_per_panel:
        factors[0] = "(load per panel)"
    return (f"reading {' / '.join(factors)}, input map {map_of_reading(reading)}, "
            f"input scaling {scaling_of_reading(reading)}")  # fmt: skip


def _geometry_outputs(settings: AnalysisSettings, out: Path) -> list[Path]:
    """steps_vs_distance.png and .csv over every finished run of the paper's experiments."""
    frame = distance_frame(settings.results_root)
    # R^2 over Table 1's runs, whose conditions differ in nothing but their targets
    table1 = frame[frame.experiment == "fig4_target_count"]
    r2 = {column: explained(table1, column) for column in ("train_mean", "test_mean")}
    # the figure's legend names every map; the CSV keeps the readings' own names
    shown = frame.assign(reading=frame.reading.map(with_map))
    written = drawn(out, "steps_vs_distance", figures.steps_against_distance, shown, r2,
                    formats=("png",))  # fmt: skip
    return [*written, write_text(out / "steps_vs_distance.csv", frame.to_csv(index=False))]


def claim_set(row_id: str, settings: AnalysisSettings) -> str:
    """Which set of the readings study a published number belongs to: ``fit`` (chose the
    reading), ``hold-out`` (judged only after the choice) or '' (neither)."""
    if row_id in settings.readings.fit:
        return "fit"
    return "hold-out" if row_id in holdout_ids(settings.readings.holdout_targets) else ""


def _outputs_of(
    settings: AnalysisSettings,
    study,
    out: Path,
    other_readings: dict[str, pd.DataFrame],
    reading: str | None,
    causes: claims.Evidence | None = None,
    main: bool = True,
) -> tuple[list[Path], pd.DataFrame]:
    """The paper's outputs of one study into ``out``, and its comparison's rows; every
    figure's title names the ``reading`` (None: every run) and its input. With the causes
    study's evidence (the default reading's report), each row that does not reproduce
    gets its measured cause (``cause``; :func:`~neuroarm.studies.causes.claims.cause_cell`).
    ``main``: the first reading's outputs, with Fig 1 (the block diagram, the same for
    every reading) and a "not run yet" figure for an experiment without runs; another
    reading's outputs draw only the experiments it ran."""
    label = _label(reading)
    comparison = Comparison(
        study, published(), settings.n_resamples, settings.seed, settings.margin
    )
    written = []
    if main:
        written += drawn(out, "fig1_block_diagram", block_diagram.block_diagram)
    for exp in EXPERIMENTS:
        if not main and not any(study[exp.name].values()):
            continue
        seeds, shown = _shared_seeds(study[exp.name].values())
        panels = [_panel(exp, value, study[exp.name].get(value), seeds) for value in exp.values]
        # an experiment that varies the load shows it per panel, not the reading's own
        named = _label(reading, load_per_panel="load" in exp.keys)
        title = f"{exp.figure}: time to target by {exp.label}\n{named}\n{shown}"
        max_steps = _max_steps(study[exp.name].values())
        written += drawn(out, exp.name, histograms.histograms, title, panels, max_steps)
        written += drawn(
            out,
            f"learning_curves_{exp.name}",
            curves.learning_curves,
            f"{exp.figure}: learning over time\n{named}\n{shown}",
            panels,
            max_steps,
            window=settings.rolling_window,
        )
    written += write_table1(comparison, out)
    rows = pd.DataFrame([r.as_dict() for r in comparison.rows()])
    rows.insert(1, "set", [claim_set(i, settings) for i in rows.id])
    if causes is not None and main:
        rows["cause"] = [claims.cause_cell(row, causes) for row in rows.itertuples()]
    markdown_text = comparison_markdown(rows, study, comparison, other_readings)
    timeout = _max_steps(c for exp in EXPERIMENTS for c in study[exp.name].values())
    points = against.points(rows, timeout)
    written += drawn(out, "paper_vs_us", against.figure, points, label, formats=("png",))
    written += [
        write_text(out / "comparison.csv", rows.to_csv(index=False)),
        write_text(out / "comparison.md", markdown_text),
        write_text(out / RUNS_FILE, runs_markdown(study)),
        *claims_outputs(
            rows,
            comparison,
            causes,
            reading,
            out,
            claims_page.ten_seed_runs_in(study) if main else None,
        ),
    ]
    return written, rows


def claims_outputs(
    rows: pd.DataFrame,
    comparison: Comparison,
    causes: claims.Evidence | None,
    reading: str | None,
    out: Path,
    ten_seeds: int | None = None,
) -> list[Path]:
    """claims.md (and claims.csv once it applies): the claims rule's table, applied to
    the comparison as regenerated once the causes study has all its runs, as the rule
    names its data; until then claims.md says how many runs it waits for. ``ten_seeds``
    (the default reading's): how many of the ten-seed runs are in."""
    if causes is None or not causes.finished:
        done = 0 if causes is None else len(causes.runs)
        waiting = claims_page.waiting_markdown(done, EXPECTED_RUNS, reading)
        return [write_text(out / "claims.md", waiting)]
    table = claim_table.table(rows, comparison.draws, published())
    return [
        write_text(out / "claims.csv", table.to_csv(index=False)),
        write_text(out / "claims.md", claims_page.markdown_text(table, reading, ten_seeds)),
    ]


def _max_steps(conditions) -> int:
    """The longest timeout [steps] of the conditions that ran (their configs'
    ``task.max_steps``); the default config's when none did."""
    ran = [condition.max_steps for condition in conditions if condition]
    return max(ran) if ran else int(compose().task.max_steps)


def _shared_seeds(conditions) -> tuple[set[int] | None, str]:
    """The seeds a figure's panels pool, and the line saying so: every seed of each
    condition where the conditions that ran have the same seeds; else only the seeds
    they all have, so no panel pools more draws than another (None: no condition ran)."""
    ran = [set(condition.seeds) for condition in conditions if condition]
    if not ran:
        return None, "not run yet"
    shared = set.intersection(*ran)
    if all(seeds == shared for seeds in ran) or not shared:
        return None, "each panel: every seed of its condition pooled"
    return shared, (f"each panel: {figures.seeds_label(shared)} pooled, the seeds every "
                    "condition has (Table 1 and the comparison use every seed)")  # fmt: skip


def _panel(
    exp, value, condition: ConditionRuns | None, seeds: set[int] | None = None
) -> tuple[str, pd.DataFrame | None]:
    """One condition's panel: its label, and the tasks of its seeds (of ``seeds`` only,
    if given) with a ``seed`` column."""
    if not condition:
        return condition_label(exp, value), None
    pooled = [seed for seed in condition.seeds if seeds is None or seed in seeds]
    tasks = pd.concat(
        [condition.tasks(seed).assign(seed=seed) for seed in pooled], ignore_index=True
    )
    label = f"{condition_label(exp, value)} [{figures.shown_of(pooled)}, " \
            f"{condition.profile} scale]"  # fmt: skip
    return label, tasks
