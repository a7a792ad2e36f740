"""Whole runs, as a user starts them: records on disk, determinism, learning, the CLI."""

import json
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import pytest
from conftest import ROOT, TINY

from neuroarm.api import write_plots
from neuroarm.config.digest import outcome_digest
from neuroarm.recording.listing import find_runs
from neuroarm.recording.records import SATURATION_COLUMNS, TASK_COLUMNS, load_tasks, read_metadata
from neuroarm.recording.runner import FINISHED, REUSED, planned, run
from neuroarm.startup import was_interrupted
from neuroarm.studies.common.summary import summarize_runs


def test_a_run_writes_a_complete_record(tiny_config):
    run_dir = run(tiny_config())
    assert {p.name for p in run_dir.iterdir()} >= {
        "config.yaml",
        "tasks.jsonl",
        "tasks.parquet",
        "metadata.json",
    }
    tasks = pd.read_parquet(run_dir / "tasks.parquet")
    assert tuple(tasks.columns) == TASK_COLUMNS
    assert list(tasks.phase) == ["train"] * 3 + ["test"] * 2
    assert list(tasks.target[:3]) == [0, 1, 2]
    assert tasks.steps.between(1, 300).all()
    assert (tasks.steps[~tasks.reached] == 300).all()
    assert all(len(xyz) == 3 for xyz in tasks.target_xyz)
    meta = read_metadata(run_dir)
    assert meta["status"] == "complete" and meta["n_tasks"] == 5 and meta["seed"] == 0
    assert meta["versions"]["nengo"] and meta["versions"]["mujoco"]
    assert len(meta["calibration"]["means"]) == len(meta["calibration"]["variances"]) == 10
    assert meta["calibration"]["mode"] == "joint_range"
    assert meta["calibration"]["periodic"] == [True, False, False, True, True] + [False] * 5
    assert meta["input_saturation"]["label"] == "not saturated"
    assert set(SATURATION_COLUMNS) <= set(tasks.columns)
    assert meta["wall_s"] > 0 and meta["total_steps"] == tasks.steps.sum()


def test_same_seed_same_config_same_tasks(tiny_config, tmp_path):
    first = load_tasks(run(tiny_config("results_root=" + str(tmp_path / "a"))))
    second = load_tasks(run(tiny_config("results_root=" + str(tmp_path / "b"))))
    # wall_s is the machine's time, the one column that may differ
    pd.testing.assert_frame_equal(first.drop(columns="wall_s"), second.drop(columns="wall_s"))
    other_seed = load_tasks(run(tiny_config("seed=1", "results_root=" + str(tmp_path / "c"))))
    assert not first.target_xyz.equals(other_seed.target_xyz)


def test_a_complete_run_is_not_recomputed_unless_forced(tiny_config):
    cfg = tiny_config()
    run_dir = run(cfg)
    stamp = read_metadata(run_dir)["finished_at"]
    assert run(cfg) == run_dir
    assert read_metadata(run_dir)["finished_at"] == stamp
    run(tiny_config("force=true"))
    assert read_metadata(run_dir)["finished_at"] != stamp


def test_training_can_be_skipped_and_phases_have_their_own_rates(tiny_config):
    tasks = load_tasks(run(tiny_config("task=test_only")))
    assert set(tasks.phase) == {"test"}
    meta = read_metadata(run(tiny_config("task=frozen_test")))
    assert (meta["train_learning_rate"], meta["test_learning_rate"]) == (5e-5, 0.0)


def test_runs_are_found_by_experiment(tiny_config, tmp_path):
    run(tiny_config("experiment_name=alpha"))
    run(tiny_config("experiment_name=alpha", "seed=1"))
    run(tiny_config("experiment_name=beta"))
    runs = find_runs(tmp_path / "results", "alpha")
    assert sorted(runs.seed) == [0, 1]
    assert set(find_runs(tmp_path / "results").experiment) == {"alpha", "beta"}


def test_the_twolink_arm_runs_the_same_protocol(tiny_config):
    meta = read_metadata(run(tiny_config("arm=twolink", "load=point_mass")))
    assert meta["arm"] == "twolink" and len(meta["calibration"]["means"]) == 4


@pytest.mark.learning
def test_learning_beats_no_learning_under_extra_gravity(compose_config, tmp_path):
    """lr 0 times out; the same run with 5e-5 reaches most targets in its test phase.

    Seed 1: seed 0's first target lies high in the workspace (z = 0.82 m) and at this
    scale needs more than 10 training cycles before it is reached at all.
    """
    scale = [
        "n_neurons=300",
        "seed=1",
        "task.train_cycles=10",
        "task.n_test_tasks=10",
        f"results_root={tmp_path}",
    ]
    frozen = load_tasks(run(compose_config(*scale, "learning_rate=0")))
    learning = load_tasks(run(compose_config(*scale, "learning_rate=5e-5")))
    assert (~frozen.reached).mean() >= 0.9, "without learning the arm cannot lift the load"
    test = learning[learning.phase == "test"]
    assert test.reached.mean() > 0.5, "after training, the network holds the load"
    assert test.steps.mean() < frozen[frozen.phase == "test"].steps.mean() - 200


def run_cli(*args: str, cwd) -> subprocess.CompletedProcess:
    return subprocess.run(
        [sys.executable, str(ROOT / "reproduce" / "run.py"), *args],
        cwd=cwd,
        capture_output=True,
        text=True,
        timeout=600,
        check=False,
    )


def test_cli_sweep_writes_one_record_per_point(tmp_path):
    result = run_cli("-m", "n_neurons=30,40", *TINY[1:], "experiment_name=sweep", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    runs = find_runs(tmp_path / "results", "sweep")
    assert sorted(runs.n_neurons) == [30, 40]
    assert set(runs.status) == {"complete"}
    for run_dir in runs.run_dir:
        assert json.loads((run_dir / "metadata.json").read_text())["n_tasks"] == 5


def test_cli_refuses_bad_input_with_one_line(tmp_path):
    result = run_cli("n_neurons=-5", cwd=tmp_path)
    assert result.returncode != 0
    lines = result.stderr.strip().splitlines()
    assert lines == ["neuroarm: invalid config: n_neurons=-5 is not allowed: an integer >= 1"]
    assert not list(tmp_path.rglob("metadata.json")), "no run started"


def test_refused_and_no_op_runs_write_nothing(tmp_path):
    """A refused run (another seed under a taken run_name, a bad value, a build-time
    rule) and a no-op rerun leave the stored run's files as they were."""
    first = run_cli(*TINY, "run_name=myrun", cwd=tmp_path)
    assert first.returncode == 0, first.stderr
    run_dir = tmp_path / "results" / "default" / "myrun"
    assert not (run_dir / ".hydra").exists(), "config.yaml and metadata.json are the record"
    assert "run.log" in {p.name for p in run_dir.iterdir()}

    def files() -> dict:  # the record; the lock only names its last holder
        return {p: p.read_bytes() for p in run_dir.rglob("*") if p.is_file() and p.name != ".lock"}

    stored = files()
    assert json.loads((run_dir / "metadata.json").read_text())["overrides"][-1] == "run_name=myrun"
    refused = run_cli(*TINY, "run_name=myrun", "seed=1", cwd=tmp_path)
    assert refused.returncode == 2 and "holds a run of a different config" in refused.stderr
    again = run_cli(*TINY, "run_name=myrun", cwd=tmp_path)
    assert again.returncode == 0, again.stderr
    assert files() == stored
    for bad in (["n_neurons=-5", *TINY[1:]], [*TINY, "load.factor=-1"]):
        result = run_cli(*bad, "experiment_name=refused", cwd=tmp_path)
        assert result.returncode == 2, result.stderr
        assert not (tmp_path / "results" / "refused").exists(), f"{bad} left files behind"


def test_an_unwritable_results_root_is_one_line(tmp_path):
    """/sys refuses a new folder even to root: EPERM on a host, EROFS in a container
    (which of the two is the machine's; the one line is the same)."""
    result = run_cli(*TINY, "results_root=/sys/neuroarm", cwd=tmp_path)
    assert result.returncode == 5
    [line] = result.stderr.strip().splitlines()
    assert re.fullmatch(
        r"neuroarm: /sys/neuroarm cannot be written \((Operation not permitted|Read-only file "
        r"system)\); choose a results_root you can write to",
        line,
    ), line


def test_summary_has_one_row_per_run_and_phase(tiny_config, tmp_path):
    run_dir = run(tiny_config())
    table = summarize_runs(tmp_path / "results")
    assert list(table.phase) == ["train", "test"]
    tasks = load_tasks(run_dir)
    train = tasks[tasks.phase == "train"]
    assert table.iloc[0].mean_steps == train.steps.mean()
    assert table.iloc[0].reached == train.reached.mean()


def test_stored_trajectories_and_run_plots(tiny_config):
    from neuroarm.recording.trajectories import load as load_trajectories

    cfg = tiny_config("record.trajectories.first=1", "record.trajectories.last=1")
    run_dir = run(cfg, after_run=write_plots)
    stored = load_trajectories(run_dir)
    assert set(stored) == {("train", 0), ("train", 2), ("test", 0), ("test", 1)}
    tasks = load_tasks(run_dir).set_index(["phase", "task"])
    for key, frame in stored.items():
        assert len(frame) == tasks.loc[key, "steps"]
        assert {"q0", "q5", "ee_x", "target_z", "distance", "adapt_torque_norm"} <= set(frame)
        assert frame.distance.iloc[-1] == pytest.approx(tasks.loc[key, "final_error"], abs=1e-6)
    assert (run_dir / "learning_curve.png").stat().st_size > 1000
    assert (run_dir / "paths.png").stat().st_size > 1000


def test_no_progress_bar_when_stdout_is_not_a_terminal(tmp_path):
    result = run_cli(*TINY, cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    assert "task/s" not in result.stderr and "%|" not in result.stderr
    assert "done: 5 tasks" in result.stderr + result.stdout


def test_an_unreadable_metadata_file_skips_that_run_only(tmp_path):
    for name in ("good", "bad"):
        (tmp_path / "exp" / name).mkdir(parents=True)
    (tmp_path / "exp" / "good" / "metadata.json").write_text(json.dumps({"seed": 0}))
    (tmp_path / "exp" / "bad" / "metadata.json").write_text("{ truncated")
    assert list(find_runs(tmp_path).run_name) == ["good"]


def _wait_until_loaded(pid: int, library: str, timeout_s: float = 60.0) -> None:
    """Until the process has mapped ``library`` (so it is past Python's own start)."""
    deadline = time.monotonic() + timeout_s
    while library not in Path(f"/proc/{pid}/maps").read_text():
        assert time.monotonic() < deadline, f"{library} never loaded"
        time.sleep(0.002)


def _wait_until_exists(path_glob: str, root: Path, timeout_s: float = 120.0) -> None:
    deadline = time.monotonic() + timeout_s
    while not list(root.glob(path_glob)):
        assert time.monotonic() < deadline, f"{path_glob} never appeared"
        time.sleep(0.002)


@pytest.mark.parametrize(
    "event",
    ["numpy loaded", "mujoco loaded", "the run started"],
)
def test_ctrl_c_while_starting_is_one_line(tmp_path, event):
    """SIGINT at a fixed point of the start (in the imports, once MuJoCo is loaded while
    Hydra composes, or once the run has begun its first task): one line on stderr, exit
    status 130, no traceback. Each point is an event of the process, not a delay."""
    process = subprocess.Popen(
        [sys.executable, str(ROOT / "reproduce" / "run.py"), *TINY, "task.max_steps=2000"],
        cwd=tmp_path, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True,
    )  # fmt: skip
    if event == "numpy loaded":
        _wait_until_loaded(process.pid, "_multiarray_umath")
    elif event == "mujoco loaded":
        _wait_until_loaded(process.pid, "libmujoco")
    else:
        _wait_until_exists("results/*/*/tasks.jsonl", tmp_path)
    process.send_signal(signal.SIGINT)
    _, stderr = process.communicate(timeout=120)
    assert "Traceback" not in stderr, stderr
    assert process.returncode == 130, stderr
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and "interrupted" in lines[0], stderr


@pytest.mark.parametrize(("name", "status"), [("SIGINT", 130), ("SIGTERM", 143)])
def test_ctrl_c_while_starting_is_not_swallowed_by_a_library(name, status):
    """A library that catches everything (as OpenGL's loader and Hydra's composing do,
    turning the interrupt into another error) cannot keep Ctrl-C (or SIGTERM) from ending
    the start."""
    script = (
        "import os, signal\n"
        "from neuroarm.startup import leave_at_ctrl_c\n"
        "leave_at_ctrl_c()\n"
        "try:\n"
        f"    os.kill(os.getpid(), signal.{name})\n"
        "    import time; time.sleep(5)\n"
        "except BaseException:\n"
        "    print('swallowed')\n"
    )
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True)
    assert result.returncode == status and "swallowed" not in result.stdout
    assert result.stderr.strip() == "neuroarm: interrupted while starting; nothing was run"


@pytest.mark.parametrize(("signum", "status"), [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_ctrl_c_during_a_run_stops_it_and_keeps_its_finished_tasks(tmp_path, signum, status):
    """After startup Ctrl-C is a KeyboardInterrupt again: the run stops, says so in one
    line with status 130, and the same command continues after the finished tasks.
    SIGTERM (SLURM's, timeout's) is the same, with status 143."""
    more = ["task.train_cycles=40", "checkpoint.every_tasks=1"]
    command = [sys.executable, str(ROOT / "reproduce" / "run.py"), *TINY, *more]
    process = subprocess.Popen(
        command, cwd=tmp_path, stderr=subprocess.PIPE, stdout=subprocess.DEVNULL, text=True
    )
    deadline = time.monotonic() + 120
    while not list(tmp_path.glob("results/*/*/checkpoint.npz")):
        assert time.monotonic() < deadline and process.poll() is None, "no checkpoint"
        time.sleep(0.01)
    process.send_signal(signum)
    _, stderr = process.communicate(timeout=120)
    assert process.returncode == status, stderr
    assert stderr.strip().splitlines()[-1].startswith("neuroarm: interrupted; finished tasks")
    assert "Traceback" not in stderr, stderr
    again = subprocess.run(command, cwd=tmp_path, capture_output=True, text=True, timeout=300)
    assert again.returncode == 0, again.stderr
    assert "resuming" in again.stderr + again.stdout


def test_an_import_error_raised_while_handling_ctrl_c_counts_as_ctrl_c():
    """numba's extension modules turn a KeyboardInterrupt mid-import into ImportError."""
    try:
        try:
            raise KeyboardInterrupt
        except KeyboardInterrupt:
            raise ImportError("numba._devicearray failed to import") from None
    except ImportError as error:
        assert was_interrupted(error)
    assert not was_interrupted(ImportError("no module named foo"))


def test_the_paper_runs_its_default_config_once(compose_config):
    """Fig 2's 5000 neurons, Fig 3's 5e-5 and Fig 5 D are one config."""
    points = [
        compose_config("+experiment=fig2_ensemble_size", "n_neurons=5000"),
        compose_config("+experiment=fig3_learning_rate", "learning_rate=5e-5"),
        compose_config("+experiment=fig5_training_variants", "task=paper"),
    ]
    assert len({p.experiment_name for p in points}) == 3
    assert len({outcome_digest(p) for p in points}) == 1
    other = compose_config("+experiment=fig2_ensemble_size", "n_neurons=2500")
    assert outcome_digest(other) != outcome_digest(points[0])


def test_a_finished_config_is_reused_by_another_experiment(tiny_config, tmp_path):
    first = run(tiny_config("experiment_name=fig3_learning_rate"))
    second_cfg = tiny_config("experiment_name=fig5_training_variants")
    assert planned(second_cfg) == REUSED
    second = run(second_cfg)
    assert second.parent.name == "fig5_training_variants"
    assert not (second / "tasks.jsonl").exists(), "nothing was simulated"
    pd.testing.assert_frame_equal(load_tasks(second), load_tasks(first))
    metadata = read_metadata(second)
    assert metadata["reused_from"] == f"fig3_learning_rate/{first.name}"
    assert metadata["experiment_name"] == "fig5_training_variants"
    assert set(find_runs(tmp_path / "results").experiment) == {
        "fig3_learning_rate", "fig5_training_variants",
    }  # fmt: skip
    assert planned(second_cfg) == FINISHED
    fresh = run(tiny_config("experiment_name=fig2_ensemble_size", "reuse=false"))
    assert (fresh / "tasks.jsonl").exists(), "reuse=false simulates"
    assert "reused_from" not in read_metadata(fresh)


def test_force_leaves_no_trajectory_of_the_earlier_run(tiny_config):
    """A run with more stored trajectories, forced again with fewer: only the new run's
    files remain."""
    run_dir = run(tiny_config("record.plots=false", "record.trajectories.first=2"))
    before = {p.name for p in (run_dir / "trajectories").glob("*.parquet")}
    again = ("record.trajectories.first=1", "record.trajectories.last=0", "force=true")
    run(tiny_config("record.plots=false", *again))
    after = {p.name for p in (run_dir / "trajectories").glob("*.parquet")}
    assert after == {"train_00000.parquet", "test_00000.parquet"} < before, (before, after)


def test_every_adaptive_term_the_config_allows_has_a_builder():
    from neuroarm.config.own_params import ADAPTIVE_TERMS
    from neuroarm.recording.build import TERM_BUILDERS

    assert sorted(TERM_BUILDERS) == sorted(ADAPTIVE_TERMS)
