"""One run of the paper's protocol from a composed config: check, build, execute.

Everything that can be wrong with a config is found before the first simulation step
(:func:`neuroarm.recording.build.build`) and raised as one :class:`ConfigError` line. A run
whose finished record exists is not run again; an unfinished one (a killed run)
continues from its last checkpoint (:mod:`neuroarm.recording.execute`).
"""

from __future__ import annotations

import contextlib
import dataclasses
import logging
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import yaml
from omegaconf import DictConfig, OmegaConf
from omegaconf.errors import OmegaConfBaseException

from neuroarm.config import schema  # noqa: F401  (registers the schemas with Hydra)
from neuroarm.config.digest import run_defining
from neuroarm.config.validation import ConfigError, validate
from neuroarm.recording import checkpoint, provenance, replacement
from neuroarm.recording.build import build, run_dir_of
from neuroarm.recording.execute import AfterRun, execute
from neuroarm.recording.lock import remove_if_free, run_lock
from neuroarm.recording.records import (
    CONFIG_FILE,
    FINAL_STATUSES,
    METADATA_FILE,
    RUN_PLOTS,
    TASKS_LOG,
    TASKS_TABLE,
    DamagedRecord,
    holds_record,
    load_tasks,
    metadata_problem,
    read_metadata,
    task_lines,
)
from neuroarm.recording.reuse import finished_twin, reuse
from neuroarm.recording.size import refuse_huge

log = logging.getLogger(__name__)
RUN_LOG = "run.log"
LOG_FORMAT = "[%(asctime)s][%(name)s][%(levelname)s] - %(message)s"


def completed_record(cfg: DictConfig) -> Path | None:
    """The run directory if it already holds a complete record of exactly this config.

    Raises ConfigError if the directory holds a record of a different config, so two
    configs that share a run name never overwrite each other silently.
    """
    run_dir = run_dir_of(cfg)
    if not (run_dir / CONFIG_FILE).exists():
        if _holds_tasks(run_dir) and not cfg.force:
            raise DamagedRecord(
                f"{run_dir}: holds finished tasks but no {CONFIG_FILE}; restore it (git "
                "checkout) or rerun with force=true to compute the run again"
            )
        return None
    stored = stored_config(run_dir)
    if stored is None:
        if cfg.force:
            return None
        raise DamagedRecord(
            f"{run_dir / CONFIG_FILE}: empty or not a config (a write cut short, e.g. by a "
            "full disk); rerun with force=true to start this run over"
        )
    if run_defining(stored) != run_defining(cfg):
        if cfg.force:
            return None
        raise ConfigError(
            f"run_name: {run_dir} holds a run of a different config; "
            "choose another run_name or results_root, or set force=true to replace it"
        )
    problem, metadata = metadata_problem(run_dir)
    if problem is not None:
        if cfg.force or not _holds_tasks(run_dir):
            # killed between writing config.yaml and metadata.json, or before its first
            # task: no finished task to lose, start afresh
            checkpoint.remove(run_dir)
            return None
        raise DamagedRecord(
            f"{run_dir / METADATA_FILE} {problem}, but the run holds finished tasks; restore "
            "it (git checkout) or rerun with force=true to compute the run again"
        )
    finished = metadata.get("status") in FINAL_STATUSES
    if finished and not cfg.force:
        load_tasks(run_dir)  # a finished record must hold its tasks: DamagedRecord if not
    if finished:
        with contextlib.suppress(OSError):  # a read-only record stays as it is
            checkpoint.remove(run_dir)  # a kill after the final write can leave one behind
    return run_dir if finished and not cfg.force else None


def _holds_tasks(run_dir: Path) -> bool:
    """Whether a run directory holds a finished task: its table, or a task log line."""
    return (run_dir / TASKS_TABLE).exists() or bool(task_lines(run_dir / TASKS_LOG))


def stored_config(run_dir: Path) -> DictConfig | None:
    """The run's stored ``config.yaml``, or None if it is empty or not a YAML mapping."""
    try:
        stored = OmegaConf.load(run_dir / CONFIG_FILE)
    except (OSError, ValueError, yaml.YAMLError, OmegaConfBaseException):
        return None
    return stored if isinstance(stored, DictConfig) and len(stored) else None


def run(
    cfg: DictConfig,
    multirun: bool = False,
    overrides: list[str] | None = None,
    after_run: AfterRun | None = None,
) -> Path:
    """Run ``cfg`` unless a finished record of it exists; return its run directory.

    An unfinished record (a killed run) is continued from its last checkpoint. Raises
    :class:`RunInProgress` if another process is running the same run. A refused run
    (bad config, a run in progress, another config's record) writes nothing, and a
    finished one is left as it is.
    ``multirun``: one of several runs of a sweep (no progress bar, a line per run).
    ``overrides``: the command line's overrides, recorded in ``metadata.json``.
    ``after_run``: called on a run finished here that asks for plots (``record.plots``).
    """
    made_empty = _empty_run_dir(cfg)  # Hydra makes it before the job starts
    try:
        validate(cfg)
        refuse_huge(cfg)
        replacement.recover(run_dir_of(cfg))  # a forced run's swap cut short by a kill
        done = completed_record(cfg)  # reads only: a finished run needs no lock to be left
        if done is not None:
            return _finished(done, cfg, after_run)
        with run_lock(run_dir_of(cfg)):
            done = completed_record(cfg)  # another process may have finished it meanwhile
            if done is not None:
                return _finished(done, cfg, after_run)
            refuse_resume_under_other_code(cfg)
            twin = reusable_twin(cfg)
            if twin is not None:
                log.info("reusing %s: the same config, finished (reuse=false reruns it)", twin)
                return reuse(twin, run_dir_of(cfg), cfg)
            built = build(cfg)
            built.metadata["overrides"] = list(overrides or [])
            replaces = cfg.force and holds_record(built.run_dir)
            target = built.run_dir
            if replaces:  # the record stays whole until the new run has finished
                built = dataclasses.replace(built, run_dir=replacement.fresh_staging(target))
            with run_log(built.run_dir):
                done = execute(built, multirun, after_run)
            return replacement.swap_in(done, target) if replaces else done
    except ConfigError:
        if made_empty is not None:
            _remove_empty(made_empty, str(cfg.results_root))
        raise


def _finished(run_dir: Path, cfg: DictConfig, after_run: AfterRun | None) -> Path:
    """A finished record found, not run again: its missing run plots are written (if its
    config asks for them), each step said in one line."""
    log.info("%s already holds a finished run (force=true reruns it)", run_dir)
    missing = [name for name in RUN_PLOTS if not (run_dir / name).exists()]
    if not (cfg.record.plots and after_run is not None and missing):
        return run_dir
    targets = np.asarray(read_metadata(run_dir)["targets_xyz"], dtype=float)
    try:
        after_run(run_dir, load_tasks(run_dir), targets)
    except OSError as error:  # a read-only record stays as it is
        log.warning("%s: its missing plots cannot be written (%s)", run_dir, error.strerror)
        return run_dir
    log.info("%s: wrote its missing plots %s", run_dir, ", ".join(missing))
    return run_dir


FINISHED, REUSED, TO_RUN = "finished", "reused", "to run"


def planned(cfg: DictConfig) -> str:
    """What running ``cfg`` would do: :data:`FINISHED` (skipped), :data:`REUSED` (another
    experiment's finished run of it), or :data:`TO_RUN`. Raises what the run would raise
    on its stored record (another config's, or damaged), so a sweep refuses it up front."""
    if completed_record(cfg) is not None:
        return FINISHED
    refuse_resume_under_other_code(cfg)
    return REUSED if reusable_twin(cfg) is not None else TO_RUN


def refuse_resume_under_other_code(cfg: DictConfig) -> None:
    """Before a run resumes from its checkpoint: the code and package versions must be
    those of the record's last segment, or ``checkpoint.allow_code_change=true``; raises
    :class:`~neuroarm.recording.provenance.CodeChanged` otherwise (before anything is built)."""
    run_dir = run_dir_of(cfg)
    resumes = cfg.checkpoint.resume and not cfg.force
    if not resumes or cfg.checkpoint.allow_code_change:
        return
    if not (run_dir / checkpoint.CHECKPOINT_FILE).exists():
        return
    try:
        metadata = read_metadata(run_dir)
    except (OSError, ValueError):  # no or damaged metadata: completed_record judged it
        return
    provenance.refuse_other_code(run_dir, provenance.last_segment(metadata))


def reusable_twin(cfg: DictConfig) -> Path | None:
    """A finished run of ``cfg`` under another experiment, if reuse is on and this run
    has not started."""
    if not cfg.reuse or cfg.force or (run_dir_of(cfg) / CONFIG_FILE).exists():
        return None
    return finished_twin(cfg)


def _empty_run_dir(cfg: DictConfig) -> Path | None:
    """The run directory if it holds nothing yet (so a refusal may remove it)."""
    try:  # as conf/config.yaml's hydra.run.dir spells it ("/..." for a blank root)
        run_dir = Path(f"{cfg.results_root}/{cfg.experiment_name}/{cfg.run_name}")
    except Exception:  # a config too broken to name its directory made none
        return None
    return run_dir if run_dir.is_dir() and not any(run_dir.iterdir()) else None


def _remove_empty(run_dir: Path, results_root_text: str) -> None:
    """Remove the lock file (only while holding it: another process's run keeps its
    directory), then the run directory and every empty folder above it up to and with
    ``results_root``, and an empty folder that a ``..`` in ``results_root`` stepped out of
    (``x/../y`` made ``x`` to leave it)."""
    if not remove_if_free(run_dir):
        return
    if not results_root_text.strip():  # a blank root (refused) put <experiment>/<run> at
        # "/" (Hydra's "${results_root}/...") or under a folder named by the blanks
        for directory in (run_dir, run_dir.parent, run_dir.parent.parent):
            with contextlib.suppress(OSError):  # not empty, or "/" itself
                directory.rmdir()
        return
    results_root = Path(results_root_text)
    root = results_root.resolve()
    directory = run_dir.resolve()
    while directory == root or root in directory.parents:
        try:
            directory.rmdir()  # the results root too: Hydra made it for this run
        except OSError:  # not empty
            return
        directory = directory.parent
    parts = results_root.parts
    for index in reversed([i for i, part in enumerate(parts) if part == ".." and i > 0]):
        with contextlib.suppress(OSError):  # not empty, or not there
            Path(*parts[:index]).rmdir()


@contextlib.contextmanager
def run_log(run_dir: Path) -> Iterator[None]:
    """Copy this process's log lines into ``<run_dir>/run.log`` while the run executes
    (appended to by every resume)."""
    handler = logging.FileHandler(run_dir / RUN_LOG, encoding="utf-8")
    handler.setFormatter(logging.Formatter(LOG_FORMAT))
    root = logging.getLogger()
    root.addHandler(handler)
    try:
        yield
    finally:
        root.removeHandler(handler)
        handler.close()
