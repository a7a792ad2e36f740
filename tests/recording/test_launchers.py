"""Sweeps beyond one process: joblib locally, submitit (its local executor stands in for
SLURM), each run in its own process, every run record written."""

import os
import subprocess
import sys

import pytest
from conftest import CONF_DIR, ROOT, TINY
from hydra import compose, initialize_config_dir

from neuroarm.recording.listing import find_runs
from neuroarm.recording.records import read_metadata

SHARE_OF_CORES = max(1, len(os.sched_getaffinity(0)) // 2)


@pytest.mark.parametrize(
    ("launcher", "threads"),
    [
        (["hydra/launcher=submitit_local", "adaptation.threads=1"], 1),
        # joblib limits its workers' numba threads to their share of the cores
        (["hydra/launcher=joblib", "hydra.launcher.n_jobs=2"], SHARE_OF_CORES),
    ],
    ids=["submitit_local", "joblib"],
)
def test_a_two_point_sweep_runs_in_separate_processes(tmp_path, launcher, threads):
    result = subprocess.run(
        [
            sys.executable,
            str(ROOT / "reproduce" / "run.py"),
            "-m",
            *launcher,
            *TINY,
            "n_neurons=50,60",
            f"results_root={tmp_path / 'results'}",
        ],
        cwd=tmp_path,
        capture_output=True,
        text=True,
        timeout=300,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    runs = find_runs(tmp_path / "results")
    assert len(runs) == 2 and set(runs.status) == {"complete"}
    assert sorted(runs.n_neurons) == [50, 60]
    metadata = [read_metadata(d) for d in runs.run_dir]
    pids = {meta["pid"] for meta in metadata}
    assert len(pids) == 2 and os.getpid() not in pids, "each run in a process of its own"
    assert [meta["threads"] for meta in metadata] == [threads, threads]
    if "hydra/launcher=joblib" in launcher:  # submitit's jobs log into its own files
        said = result.stdout + result.stderr
        for place in ("(1 of 2)", "(2 of 2)"):
            assert f"run {place} " in said and f"done {place}: " in said, said[-2000:]


def test_a_run_outside_a_sweep_has_no_place_in_one():
    from neuroarm.recording.progress import sweep_place

    assert sweep_place() == ""


def test_the_cluster_launcher_config_composes():
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        cfg = compose("config", overrides=["hydra/launcher=slurm"], return_hydra_config=True)
    launcher = cfg.hydra.launcher
    assert launcher._target_.endswith("SlurmLauncher")
    assert launcher.cpus_per_task == 2 and launcher.max_num_timeout >= 1
