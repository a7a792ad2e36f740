"""The registry of studies: each output name of ``make figures`` and the study that writes
it, and :func:`build`, which writes the ones asked for, all or nothing.

paper             Figs 1-5, learning curves, Table 1, comparison.md|csv, steps_vs_distance
readings          readings.md|csv, readings.png, sensitivity.png (the readings study)
controllers       controllers.md|csv|png (PD / integral / SNN)
precision         precision.md|csv (32 bits against 64)
learning          learning.md|csv, learning_runs.csv, learning_curves.csv, learning.png
input_map         input_map.md|csv (sct against tfww, paired)
input_scaling     input_scaling.md|csv (joint_range against calibrate)
variance          variance.md|csv (targets against network)
default_reading   default_reading.md|csv (the default on seeds 3-9)
pretraining       pretraining.md|csv|png (pre-training strategies)
target_sets       target_sets.md|csv|png, target_sets_summary.csv, target_sets_effects.csv
distance          distance_law.md|csv|png (steps against the reach, causes_rule.md)
pes_scaling       pes_scaling.md|csv|png (the PES-scaling side test)
causes            causes.md|csv|png (the causes study, H1-H5)
"""

from __future__ import annotations

import dataclasses
import json
import logging
import os
import shutil
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

from joblib import Parallel, delayed

from neuroarm.recording import reads
from neuroarm.studies.causes import report as causes_report
from neuroarm.studies.common.settings import OUTPUTS, AnalysisSettings
from neuroarm.studies.common.staging import STAGING, publish, remove_dead_staging
from neuroarm.studies.controllers import report as controllers_report
from neuroarm.studies.default_reading import report as default_reading_report
from neuroarm.studies.distance import report as distance_report
from neuroarm.studies.input_map import report as input_map_report
from neuroarm.studies.input_scaling import report as input_scaling_report
from neuroarm.studies.learning import report as learning_report
from neuroarm.studies.paper import outputs as paper_outputs
from neuroarm.studies.pes_scaling import report as pes_scaling_report
from neuroarm.studies.precision import report as precision
from neuroarm.studies.pretraining import report as pretraining_report
from neuroarm.studies.readings import report as readings_report
from neuroarm.studies.sources import (
    claimed,
    manifest,
    problems,
    short_digest,
    sources_path,
    unclaimed,
)
from neuroarm.studies.target_sets import report as target_sets_report
from neuroarm.studies.variance import report as variance_report
from neuroarm.viz import figures

log = logging.getLogger(__name__)
Writer = Callable[[AnalysisSettings, Path], list[Path]]
# output name -> its study's writer (settings, folder) -> the files written
STUDIES: dict[str, Writer] = {
    "paper": paper_outputs.write,
    "readings": readings_report.write,
    "controllers": controllers_report.write,
    "precision": precision.write,
    "learning": learning_report.write,
    "input_map": input_map_report.write,
    "input_scaling": input_scaling_report.write,
    "variance": variance_report.write,
    "default_reading": default_reading_report.write,
    "pretraining": pretraining_report.write,
    "target_sets": target_sets_report.write,
    "distance": distance_report.write,
    "pes_scaling": pes_scaling_report.write,
    "causes": causes_report.write,
}
assert tuple(STUDIES) == OUTPUTS, "common.settings.OUTPUTS names the registry's studies"
# the studies that take longest from an empty cache, longest first (target_sets: 800
# random forests fitted for its permutation baseline; paper: some sixty figures drawn;
# benchmarks/results/figures_timings.md): started first, so the others fill the other core
LONGEST_COLD = ("target_sets", "paper")
# the settings that do not shape a study's files: where they go, which studies are
# written, how many at once, and whether fresh ones are written again
NOT_SHAPING = ("out_dir", "outputs", "jobs", "only_stale")


def settings_digest(settings: AnalysisSettings) -> str:
    """A digest of the settings that shape a study's files: every key of
    ``conf/analysis.yaml`` but :data:`NOT_SHAPING` (the records' roots count: the same
    records under another root are other paths in the files)."""
    shaping = {key: value for key, value in dataclasses.asdict(settings).items()
               if key not in NOT_SHAPING}  # fmt: skip
    return short_digest(json.dumps(shaping, sort_keys=True, default=str).encode())


def to_write(settings: AnalysisSettings) -> list[str]:
    """The studies of ``settings.outputs`` to write, in the registry's order: with
    ``only_stale``, only those whose stored files are not what they would write now
    (:func:`~neuroarm.studies.sources.problems`, under these settings); each study left
    as it is is logged."""
    chosen = [output for output in STUDIES if output in settings.outputs]
    if not settings.only_stale:
        return chosen
    digest = settings_digest(settings)
    stale_ones = []
    for output in chosen:
        found = problems(settings.out_dir, output, STUDIES[output].__module__, digest)
        if found:
            stale_ones.append(output)
        else:
            log.info("%s: its files are what it would write now; left as they are", output)
    return stale_ones


def build(settings: AnalysisSettings) -> list[Path]:
    """Write each study of ``settings.outputs`` (with ``settings.only_stale``, each whose
    stored files are stale: :func:`to_write`), ``settings.jobs`` of them at a time.

    Every study reads only run records and writes only its own files, so none waits for
    another: with ``jobs`` above 1 they are written side by side, each in a process of
    its own (joblib), and the files are the same bytes as one after another (tested).
    They start longest first (:func:`started_first`); each is logged as it finishes.

    All or nothing: every file is written into a staging folder inside ``out_dir`` first
    and published only once all of them are written, in one atomic exchange of the whole
    folder (:func:`~neuroarm.studies.common.staging.publish`), so an error or a kill
    leaves the stored outputs as they were, never old and new mixed. A rebuilt study's
    files that it no longer writes (those its old sources file names, and it did not
    write now) leave with the exchange; another study's files stay.
    """
    settings.out_dir.mkdir(parents=True, exist_ok=True)
    remove_dead_staging(settings.out_dir)
    chosen = to_write(settings)
    if not chosen:
        return []
    staging = Path(tempfile.mkdtemp(prefix=f"{STAGING}{os.getpid()}-", dir=settings.out_dir))
    try:
        staged, retired = [], set()
        jobs = Parallel(n_jobs=min(settings.jobs, max(len(chosen), 1)), return_as="generator")
        started = started_first(chosen)
        for output, (written, seconds) in zip(
            started,
            jobs(delayed(_write_one)(output, settings, staging) for output in started),
            strict=True,
        ):
            log.info("%s: %d files in %.1f s", output, len(written), seconds)
            staged += written
            now = {p.relative_to(staging).as_posix() for p in written}
            retired |= {settings.out_dir / old for old in claimed(settings.out_dir, output) - now}
        return publish(settings.out_dir, staging, staged, retired)
    finally:
        shutil.rmtree(staging, ignore_errors=True)


def started_first(chosen: list[str]) -> list[str]:
    """``chosen`` in the order they are started: :data:`LONGEST_COLD` first, then the
    registry's order (the longest first keeps both cores busy to the end)."""
    return [o for o in LONGEST_COLD if o in chosen] + [o for o in chosen if o not in LONGEST_COLD]


def _write_one(output: str, settings: AnalysisSettings, staging: Path) -> tuple[list[Path], float]:
    """One study's files into ``staging`` (in whichever process runs it), with its
    sources file (:mod:`~neuroarm.studies.sources`), and its time [s]."""
    started = time.perf_counter()
    figures.set_style()
    with reads.logged() as read:
        written = STUDIES[output](settings, staging)
    kept = sources_path(staging, output)
    kept.parent.mkdir(parents=True, exist_ok=True)
    kept.write_text(
        manifest(STUDIES[output].__module__, staging, written, read, settings_digest(settings))
    )
    return [*written, kept], time.perf_counter() - started


def stale(out_dir: Path, settings: AnalysisSettings | None = None) -> list[str]:
    """Why the files under ``out_dir`` may not be what the registry's studies would write
    from the records and code as they are now (and, given ``settings``, under them), one
    line each (empty: they are), from the sources files alone, no study run
    (:func:`~neuroarm.studies.sources.problems`)."""
    digest = None if settings is None else settings_digest(settings)
    found = [line for output, writer in STUDIES.items()
             for line in problems(out_dir, output, writer.__module__, digest)]  # fmt: skip
    if all(sources_path(out_dir, output).is_file() for output in STUDIES):
        found += unclaimed(out_dir, set().union(*(claimed(out_dir, o) for o in STUDIES)))
    return found
