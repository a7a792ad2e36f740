"""Rerun a stored record's config and compare the rerun with it, by the verify rule
(``src/neuroarm/data/verify_rule.md``).

Exact where versions and machine match (every task column but ``wall_s``); otherwise by
tolerance: the test mean and test reach rate within 3 times the machine check's sd of
paired differences (``paper_figures/machine_check.csv``), for records of at least
:data:`MIN_TEST_TASKS` test tasks.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from datetime import UTC, datetime
from pathlib import Path

import pandas as pd
from omegaconf import DictConfig, OmegaConf

from neuroarm.config.compose import compose
from neuroarm.config.digest import ADDED_AT_DEFAULT, NOT_HASHED, SCALING_MODE_ONLY
from neuroarm.recording import provenance
from neuroarm.recording.damage import damage_of
from neuroarm.recording.records import (
    CONFIG_FILE,
    FINAL_STATUSES,
    STATUS_COMPLETE,
    DamagedRecord,
    load_tasks,
    read_metadata,
)
from neuroarm.recording.same_tasks import task_differences
from neuroarm.task.schedule import TEST

SAME, DIFFER = "same tasks", "records differ"
AGREE, BEYOND, NOT_COMPARABLE = (
    "agrees within tolerance",
    "differs beyond tolerance",
    "not comparable",
)
EXIT_STATUS = {SAME: 0, AGREE: 0, DIFFER: 1, BEYOND: 1, NOT_COMPARABLE: 7}
TOLERANCE_SDS = 3.0
MIN_TEST_TASKS = 200
MACHINE_KEYS = ("cpu", "isa_level", "numpy_simd", "blas_kernels")
# keys that a record made before them lacks and its scaling mode never reads
KEYS_OF_OTHER_MODES = {dotted: earlier for dotted, (_, earlier) in SCALING_MODE_ONLY.items()}
_MISSING = object()


@dataclass(frozen=True)
class Verdict:
    verdict: str
    detail: str

    @property
    def exit_status(self) -> int:
        return EXIT_STATUS[self.verdict]

    def line(self, record: Path) -> str:
        return f"{record}: {self.verdict} ({self.detail})"


VERIFICATIONS = "verifications.csv"  # in runs/: every verdict make verify gave
LOG_COLUMNS = ("record", "verdict", "cpu", "isa_level", "blas_kernels", "rerun_commit",
               "rerun_dirty", "at")  # fmt: skip


def append_verification(log: Path, record: Path, rerun: Path, verdict: Verdict) -> None:
    """Add one row to ``log`` (a CSV of :data:`LOG_COLUMNS`): which record was rerun
    (its ``<experiment>/<run>``), the verdict, and the machine and code that made the
    rerun (its last segment), so the CPU kinds a record reproduces on are read from
    measurements."""
    made = provenance.last_segment(read_metadata(rerun))
    machine = made.get("machine") or {}
    row = {
        "record": f"{record.parent.name}/{record.name}",
        "verdict": verdict.verdict,
        "cpu": machine.get("cpu", ""),
        "isa_level": machine.get("isa_level", ""),
        "blas_kernels": "; ".join(machine.get("blas_kernels") or []),
        "rerun_commit": (made.get("git_commit") or "")[:12],
        "rerun_dirty": made.get("git_dirty"),
        "at": datetime.now(UTC).strftime("%Y-%m-%d %H:%M UTC"),
    }
    frame = pd.DataFrame([row], columns=list(LOG_COLUMNS))
    frame.to_csv(log, mode="a", header=not Path(log).exists(), index=False)


def same_setting(stored: dict, now: dict) -> list[str]:
    """What differs between a record's last segment and this process: tracked versions
    and the machine's CPU model, ISA level, SIMD extensions and OpenBLAS kernels, the
    kernels only where the record names them (empty: none)."""
    found = []
    before, after = stored.get("versions") or {}, now["versions"]
    for name in sorted(set(before) | set(after)):
        if name != "neuroarm" and before.get(name) != after.get(name):
            found.append(f"{name} {before.get(name)} -> {after.get(name)}")
    machine = stored.get("machine") or {}
    # a record made before its kernels were recorded ran OpenBLAS's own choice, which its
    # rerun runs too (neuroarm.blas.use_kernels_of): its CPU model stands for them
    keys = [k for k in MACHINE_KEYS if k != "blas_kernels" or "blas_kernels" in machine]
    for key in keys:
        if machine.get(key) != now["machine"].get(key):
            found.append(f"machine {key} {machine.get(key, 'unknown')}")
    return found


def test_numbers(tasks: pd.DataFrame) -> tuple[float, float, int]:
    """The test phase's mean steps, reach rate [%] and number of tasks."""
    test = tasks[tasks.phase == TEST]
    return float(test.steps.mean()), 100.0 * float(test.reached.mean()), len(test)


def tolerances(machine_check: Path) -> dict[str, float]:
    """3 sd of the machine check's paired differences: test mean [steps] and reach [points]."""
    table = pd.read_csv(machine_check).set_index("outcome")
    return {k: TOLERANCE_SDS * float(table.loc[k, "sd"]) for k in ("test_mean", "test_reach")}


def compare(record: Path, rerun: Path, differs: list[str], machine_check: Path) -> Verdict:
    """The rule's verdict on a rerun of ``record`` (``differs``: :func:`same_setting`)."""
    ours, theirs = load_tasks(record), load_tasks(rerun)
    if not differs:
        found = task_differences(ours, theirs)
        return (
            Verdict(DIFFER, "; ".join(found))
            if found
            else Verdict(SAME, "every column but wall_s, same versions and machine")
        )
    setting = "; ".join(differs)
    mean, reach, n_test = test_numbers(ours)
    if n_test < MIN_TEST_TASKS:
        return Verdict(NOT_COMPARABLE, f"{setting}; {n_test} test tasks < {MIN_TEST_TASKS}")
    limits = tolerances(machine_check)
    rerun_mean, rerun_reach, _ = test_numbers(theirs)
    gaps = {"test_mean": abs(rerun_mean - mean), "test_reach": abs(rerun_reach - reach)}
    shown = ", ".join(f"{k} differs by {gaps[k]:.2f} (tolerance {limits[k]:.2f})" for k in gaps)
    within = all(gaps[k] <= limits[k] for k in gaps) and not any(map(math.isnan, gaps.values()))
    return Verdict(AGREE if within else BEYOND, f"{setting}; {shown}")


def _readable_metadata(record: Path):
    """The record's metadata.json, or a :class:`DamagedRecord` saying it cannot be read."""
    try:
        return read_metadata(record)
    except (OSError, ValueError) as error:
        raise DamagedRecord(f"{record}: its metadata.json cannot be read ({error})") from None


def stored_setting(record: Path) -> dict:
    """The record's last segment, after checking it is a finished, readable record."""
    metadata = _readable_metadata(record)
    if not isinstance(metadata, dict) or metadata.get("status") not in FINAL_STATUSES:
        raise DamagedRecord(f"{record}: not a finished record (status missing or unfinished)")
    if not (record / CONFIG_FILE).is_file():
        raise DamagedRecord(f"{record}: no {CONFIG_FILE}")
    why = damage_of(record)  # the table's schema, metadata against config, folder, tasks
    if why is not None:
        raise DamagedRecord(f"{record}: {why}")
    return provenance.last_segment(metadata)


def sample(runs_root: Path) -> list[Path]:
    """The records ``make verify-sample`` reruns: one per experiment folder of
    ``runs_root``, its complete record made by a run (not reused from a twin) with the
    fewest simulated steps (``total_steps``; the first by name on a tie), so that every
    experiment's code path is rerun at the least cost. An experiment with no such record
    is left out; an unreadable metadata.json is a :class:`DamagedRecord`."""
    chosen = []
    for experiment in sorted(p for p in runs_root.iterdir() if p.is_dir()):
        candidates = []
        for record in sorted(p for p in experiment.iterdir() if (p / "metadata.json").is_file()):
            meta = _readable_metadata(record)
            if meta.get("status") == STATUS_COMPLETE and not meta.get("reused_from"):
                candidates.append((int(meta.get("total_steps") or 0), record.name, record))
        if candidates:
            chosen.append(min(candidates)[2])
    return chosen


def rerun_config(record: Path, scratch: Path):
    """The record's stored config, to be run into ``scratch`` (no reuse, no plots).

    A key added since the record was made is filled in: an outcome key at the value
    every earlier run had (:data:`~neuroarm.config.digest.ADDED_AT_DEFAULT`, and a
    scaling mode's keys), a key that shapes no outcome (the digest's ``NOT_HASHED``:
    checkpointing, recording, progress) at today's default; every key the record holds
    keeps its value."""
    cfg = OmegaConf.load(record / CONFIG_FILE)
    for dotted, earlier in {**ADDED_AT_DEFAULT, **KEYS_OF_OTHER_MODES}.items():
        if OmegaConf.select(cfg, dotted, default=_MISSING) is _MISSING:
            OmegaConf.update(cfg, dotted, earlier, force_add=True)  # a key added since
    today = compose()
    for dotted in NOT_HASHED:
        default = OmegaConf.select(today, dotted, default=_MISSING)
        stored = OmegaConf.select(cfg, dotted, default=_MISSING)
        if default is _MISSING or dotted == "hydra":
            continue
        if stored is _MISSING:
            OmegaConf.update(cfg, dotted, default, force_add=True)
        elif isinstance(default, DictConfig) and isinstance(stored, DictConfig):
            OmegaConf.update(cfg, dotted, OmegaConf.merge(default, stored), force_add=True)
    cfg.results_root = str(scratch)
    cfg.reuse = False
    cfg.record.plots = False
    cfg.progress = "off"
    return cfg
