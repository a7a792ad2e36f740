"""runs/index.csv: one row per finished run record, saying what it is, so a run can be
found by what it is rather than by its digest.

Columns: experiment, run_name, reading (the readings study's name of its config),
input_map, input_scaling (``none`` without a network), seed, target_seed, n_neurons,
learning_rate, n_targets, profile (scale), status, n_tasks, saturation, git_commit (of
its first segment) and machine (its segments' CPU models with their ISA levels, as
``AMD EPYC (x86-64-v3)``, so that two kinds of CPU sold under one name are told apart;
"machine unknown" for a record made before segments named it), outcome (the first 12
of its outcome digest: the config without the experiment's name) and copy_of.

One condition (one outcome digest) can have several records: another experiment's run
of it, reused (its metadata's ``reused_from``), or computed again. One of them is the
record of the condition (:func:`record_of_condition`); each of the others names it in
``copy_of`` (``<experiment>/<run_name>``), which is empty for the record itself.
Unfinished runs (a run in progress, a killed one) are not listed.
"""

from __future__ import annotations

from pathlib import Path

import pandas as pd

from neuroarm.recording import provenance
from neuroarm.recording.listing import record_dirs
from neuroarm.recording.provenance import machines_of
from neuroarm.recording.record_configs import read_config
from neuroarm.recording.records import CONFIG_FILE, FINAL_STATUSES, METADATA_FILE, read_metadata
from neuroarm.recording.reuse import stored_outcome
from neuroarm.recording.saturation import UNMEASURED
from neuroarm.studies.common.reading_names import input_map_of, reading_of, scaling_of

INDEX_FILE = "index.csv"
COLUMNS = ("experiment", "run_name", "reading", "input_map", "input_scaling", "seed",
           "target_seed", "n_neurons", "learning_rate", "n_targets", "profile", "status",
           "n_tasks", "saturation", "git_commit", "machine", "outcome", "copy_of")  # fmt: skip


def catalogue(results_root: Path) -> pd.DataFrame:
    """One row per finished run under ``results_root`` (a config and metadata whose
    status is final), in path order."""
    rows = []
    for run_dir in record_dirs(results_root):
        if not (run_dir / METADATA_FILE).is_file() or not (run_dir / CONFIG_FILE).is_file():
            continue
        meta = read_metadata(run_dir)
        if meta.get("status") not in FINAL_STATUSES:
            continue
        cfg = read_config(run_dir)
        machines = machines_of(meta)
        target_seed = cfg.task.get("target_seed")
        is_network = cfg.adaptation.get("name", "network") == "network"
        rows.append({
            "experiment": run_dir.parent.name, "run_name": run_dir.name,
            "reading": reading_of(cfg), "input_map": input_map_of(cfg),
            "input_scaling": scaling_of(cfg) if is_network else "none",
            "seed": int(cfg.seed),
            "target_seed": int(cfg.seed if target_seed is None else target_seed),
            "n_neurons": int(cfg.n_neurons), "learning_rate": float(cfg.learning_rate),
            "n_targets": int(cfg.n_targets), "profile": cfg.get("profile", "paper"),
            "status": meta.get("status"), "n_tasks": meta.get("n_tasks"),
            "saturation": (meta.get("input_saturation") or {}).get("label", UNMEASURED),
            "git_commit": (meta.get("git_commit") or "")[:12],
            "machine": "machine unknown" if machines == ["not recorded"] else "; ".join(machines),
            "outcome": stored_outcome(run_dir, meta)[:12],
            "copy_of": "",
            **_choice_keys(meta),
        })  # fmt: skip
    frame = pd.DataFrame(rows)
    if len(frame):
        for _, group in frame.groupby("outcome"):
            chosen = record_of_condition(group)
            copies = group.index[group.index != chosen]
            frame.loc[copies, "copy_of"] = f"{frame.experiment[chosen]}/{frame.run_name[chosen]}"
    return frame.reindex(columns=list(COLUMNS)).astype({"n_tasks": "Int64"})


def _choice_keys(meta: dict) -> dict:
    """What :func:`record_of_condition` chooses by: computed here or reused, made under
    the BLAS pin (its last segment names the OpenBLAS kernels), when it finished."""
    machine = provenance.last_segment(meta).get("machine") or {}
    return {
        "_reused": bool(meta.get("reused_from")),
        "_pinned": bool(machine.get("blas_kernels")),
        "_finished_at": str(meta.get("finished_at") or ""),
    }


def record_of_condition(group: pd.DataFrame) -> int:
    """The index (in ``group``: one condition's rows of :func:`catalogue`) of the record
    of the condition: one that computed its table (not reused), made under the BLAS pin
    if any was (:mod:`neuroarm.blas`: the records other machines can reproduce), the
    first of those to finish (later copies never displace it), then by path."""
    order = group.assign(_unpinned=~group._pinned.astype(bool)).sort_values(
        ["_reused", "_unpinned", "_finished_at", "experiment", "run_name"], kind="stable"
    )
    return int(order.index[0])


def write_index(results_root: Path) -> Path:
    path = Path(results_root) / INDEX_FILE
    catalogue(results_root).to_csv(path, index=False)
    return path
