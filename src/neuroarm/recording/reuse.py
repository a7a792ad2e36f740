"""A config is run once: a finished run of it under another experiment is reused.

Fig 2's 5000 neurons, Fig 3's learning rate 5e-5 and Fig 5 D are the same config under
three experiment names. The first of them to finish is run; the others find it by
:func:`neuroarm.config.digest.outcome_digest` (the config without the experiment's
name) and get a record of their own that :func:`neuroarm.recording.listing.find_runs` sees
like any other: their own ``config.yaml``, the twin's ``tasks.parquet`` (a hard link
where the filesystem allows, else a copy) and the twin's ``metadata.json`` with this
run's names and ``reused_from`` (the twin's directory, relative to the results root).
"""

from __future__ import annotations

import functools
import os
import shutil
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from neuroarm.config.digest import outcome_digest
from neuroarm.recording.atomic_files import write_text
from neuroarm.recording.listing import record_dirs
from neuroarm.recording.record_configs import read_config
from neuroarm.recording.recorder import write_metadata
from neuroarm.recording.records import (
    CONFIG_FILE,
    FINAL_STATUSES,
    METADATA_FILE,
    TASKS_TABLE,
    read_metadata,
)

OUTCOME_KEY = "outcome_digest"  # in metadata.json since runs record it
# metadata fields that equal runs share: compared first, so a run start loads the stored
# config only of runs that may be its twin
QUICK_KEYS = ("seed", "n_neurons", "n_targets", "learning_rate", "task_name", "n_ensembles")


def stored_outcome(run_dir: Path, metadata: dict[str, Any]) -> str:
    """The outcome digest of a stored run (computed from its config for runs from before
    runs recorded it)."""
    if OUTCOME_KEY in metadata:
        return metadata[OUTCOME_KEY]
    stored = run_dir / CONFIG_FILE
    return _config_outcome(stored, stored.stat().st_mtime_ns)


@functools.lru_cache(maxsize=4096)
def _config_outcome(config_path: Path, mtime_ns: int) -> str:
    """The config's outcome digest, from its parse kept by content (read_config)."""
    return outcome_digest(read_config(config_path.parent))


def finished_twin(cfg: DictConfig) -> Path | None:
    """A finished run of the same config under another experiment of ``results_root``."""
    wanted = outcome_digest(cfg)
    quick = {
        "seed": cfg.seed, "n_neurons": cfg.n_neurons, "n_targets": cfg.n_targets,
        "learning_rate": cfg.learning_rate, "task_name": cfg.task.name,
        "n_ensembles": cfg.adaptation.n_ensembles,
    }  # fmt: skip
    for run_dir in record_dirs(Path(cfg.results_root)):
        if run_dir.parent.name == cfg.experiment_name or not (run_dir / METADATA_FILE).is_file():
            continue
        try:
            metadata = read_metadata(run_dir)
            if metadata.get("status") not in FINAL_STATUSES or metadata.get("reused_from"):
                continue
            if any(metadata.get(key) != quick[key] for key in QUICK_KEYS):
                continue
            digest = stored_outcome(run_dir, metadata)
        except (OSError, ValueError):  # damaged records are find_runs' to report
            continue
        if digest == wanted and (run_dir / TASKS_TABLE).exists():
            return run_dir
    return None


def reuse(twin: Path, run_dir: Path, cfg: DictConfig) -> Path:
    """Give ``run_dir`` a record of ``cfg`` made of ``twin``'s results; return it."""
    run_dir.mkdir(parents=True, exist_ok=True)
    write_text(run_dir / CONFIG_FILE, OmegaConf.to_yaml(cfg, resolve=True))
    table = run_dir / TASKS_TABLE
    table.unlink(missing_ok=True)
    try:
        os.link(twin / TASKS_TABLE, table)
    except OSError:  # another filesystem, or none with hard links
        shutil.copyfile(twin / TASKS_TABLE, table)
    metadata: dict[str, Any] = {
        **read_metadata(twin),
        "experiment_name": cfg.experiment_name,
        "run_name": cfg.run_name,
        "reused_from": str(twin.relative_to(Path(cfg.results_root))),
    }
    write_metadata(run_dir, metadata)
    return run_dir
