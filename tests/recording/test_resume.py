"""A run that was killed continues from its checkpoint and ends exactly as if never stopped."""

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
from conftest import ROOT, TINY

from neuroarm.recording import checkpoint
from neuroarm.recording.lock import LOCK_FILE, NotWritable, RunInProgress, remove_if_free, run_lock
from neuroarm.recording.records import (
    TASKS_LOG,
    DamagedRecord,
    load_tasks,
    read_metadata,
    read_task_log,
    task_lines,
)
from neuroarm.recording.runner import run
from neuroarm.task.loop import ClosedLoop

# Long enough (54 tasks, a few seconds of stepping) to be killed at many points.
RESUMABLE = [
    *TINY,
    "n_neurons=200",
    "task.train_cycles=2",
    "task.n_test_tasks=48",
    "checkpoint.every_tasks=2",
    "record.plots=false",
]


def same_tasks(a: pd.DataFrame, b: pd.DataFrame) -> None:
    """Equal in every column but wall_s, the machine's time."""
    pd.testing.assert_frame_equal(a.drop(columns="wall_s"), b.drop(columns="wall_s"))


@pytest.mark.parametrize("backend", ["fused", "nengo"])
def test_a_crashed_run_resumes_to_the_same_tasks(tiny_config, tmp_path, monkeypatch, backend):
    # 3 training then 2 test tasks: the one checkpoint is at the phase boundary
    overrides = [f"adaptation.backend={backend}", "checkpoint.every_tasks=10"]
    reference = load_tasks(run(tiny_config(*overrides, f"results_root={tmp_path / 'a'}")))

    cfg, run_dir = crashed_run(tiny_config, tmp_path / "b", monkeypatch, overrides)
    assert len(read_task_log(run_dir)) == 4 and checkpoint.load(run_dir).tasks_done == 3

    resumed = load_tasks(run(cfg))
    same_tasks(resumed, reference)
    meta = read_metadata(run_dir)
    assert meta["status"] == "complete"
    assert [s["first_task"] for s in meta["segments"]] == [0, 3]
    assert checkpoint.load(run_dir) is None, "a finished run keeps no checkpoint"


def crashed_run(
    tiny_config, results_root, monkeypatch, overrides=("checkpoint.every_tasks=10",), at=5
):
    """A run killed in its task ``at`` (the fifth: checkpoint after 3, 4 tasks in the log)."""
    cfg = tiny_config(*overrides, f"results_root={results_root}")
    reach = ClosedLoop.reach
    calls = {"n": 0}

    def crash_in_task_five(self, *args, **kwargs):
        calls["n"] += self.adapter is not None  # not the PD-only calibration reaches
        if calls["n"] == at:
            raise RuntimeError("simulated crash")
        return reach(self, *args, **kwargs)

    monkeypatch.setattr(ClosedLoop, "reach", crash_in_task_five)
    with pytest.raises(RuntimeError, match="simulated crash"):
        run(cfg)
    monkeypatch.setattr(ClosedLoop, "reach", reach)
    return cfg, Path(cfg.results_root) / cfg.experiment_name / cfg.run_name


def insert_line(log: Path, index: int, line: str) -> None:
    lines = log.read_text().splitlines(keepends=True)
    log.write_text("".join([*lines[:index], line, *lines[index:]]))


def test_a_blank_line_in_the_task_log_loses_no_task(tiny_config, tmp_path, monkeypatch):
    reference = load_tasks(
        run(tiny_config("checkpoint.every_tasks=10", f"results_root={tmp_path / 'a'}"))
    )
    cfg, run_dir = crashed_run(tiny_config, tmp_path / "b", monkeypatch)
    insert_line(run_dir / TASKS_LOG, 1, "\n")
    same_tasks(load_tasks(run(cfg)), reference)


def test_a_damaged_task_log_is_refused_naming_its_line(tiny_config, tmp_path, monkeypatch):
    cfg, run_dir = crashed_run(tiny_config, tmp_path, monkeypatch)
    insert_line(run_dir / TASKS_LOG, 1, "not json\n")
    with pytest.raises(DamagedRecord, match=r"tasks.jsonl:2: not a task record"):
        run(cfg)
    assert len((run_dir / TASKS_LOG).read_text().splitlines()) == 5, "the log is left as it was"


def test_resume_false_starts_over(tiny_config, monkeypatch):
    cfg = tiny_config("checkpoint.every_tasks=1")
    reach = ClosedLoop.reach

    def crash_in_task_three(self, *args, **kwargs):
        if len(read_task_log(Path(cfg.results_root) / "default" / cfg.run_name)) == 2:
            raise RuntimeError("simulated crash")
        return reach(self, *args, **kwargs)

    monkeypatch.setattr(ClosedLoop, "reach", crash_in_task_three)
    with pytest.raises(RuntimeError):
        run(cfg)
    monkeypatch.setattr(ClosedLoop, "reach", reach)
    run_dir = run(tiny_config("checkpoint.every_tasks=1", "checkpoint.resume=false"))
    assert len(read_metadata(run_dir)["segments"]) == 1
    assert len(load_tasks(run_dir)) == 5


def test_checkpoints_restore_arm_and_network_exactly(tiny_config, tmp_path):
    """Save mid-run, run on; restore into a fresh build, run on: the same steps."""
    from neuroarm.recording.build import build

    first = build(tiny_config())
    target = first.targets[0]
    for _ in range(150):
        first.loop.step(target)
    saved = checkpoint.Checkpoint(3, 150, 0.0, first.loop.arm.get_state(), first.network.state())
    checkpoint.save(tmp_path, saved)
    for _ in range(100):
        first.loop.step(target)

    second = build(tiny_config())
    restored = checkpoint.load(tmp_path)
    second.loop.arm.set_state_from(restored.arm)
    second.network.set_state(restored.network)
    for _ in range(100):
        second.loop.step(target)
    np.testing.assert_array_equal(second.loop.arm.data.qpos, first.loop.arm.data.qpos)
    np.testing.assert_array_equal(second.loop.arm.data.qvel, first.loop.arm.data.qvel)
    for a, b in zip(second.network.weights, first.network.weights, strict=True):
        np.testing.assert_array_equal(a, b)


def _start(cwd: Path) -> subprocess.Popen:
    return subprocess.Popen(
        [sys.executable, str(ROOT / "reproduce" / "run.py"), *RESUMABLE],
        cwd=cwd,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        start_new_session=True,
    )


def _kill_when(process: subprocess.Popen, log: Path, rows: int, at_checkpoint: bool) -> int:
    """SIGKILL ``process`` as soon as its task log holds ``rows`` rows (the kill lands
    inside task ``rows``), or, with ``at_checkpoint``, as soon as the checkpoint after
    them is on disk: events of the run, not moments of wall time."""
    checkpoint_file = log.parent / checkpoint.CHECKPOINT_FILE
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and process.poll() is None:
        if log.exists() and log.read_bytes().count(b"\n") >= rows:
            if not at_checkpoint:
                break
            saved = checkpoint.load(log.parent) if checkpoint_file.exists() else None
            if saved is not None and saved.tasks_done >= rows:
                break
        time.sleep(0.001)
    os.killpg(process.pid, signal.SIGKILL)
    process.wait()
    return process.returncode


@pytest.mark.parametrize(("first", "second"), [(5, 30), (12, 44)])
@pytest.mark.parametrize("at_checkpoint", [False, True], ids=["mid-task", "after-checkpoint"])
def test_killed_twice_gives_the_uninterrupted_tasks(
    tiny_config, tmp_path, first, second, at_checkpoint
):
    """Killed twice, at fixed tasks of the run (mid-task, or right after a checkpoint),
    then finished: the same tasks as a run that never stopped."""
    reference_dir = run(tiny_config(*RESUMABLE[len(TINY) :], f"results_root={tmp_path / 'ref'}"))
    reference = load_tasks(reference_dir)
    log = tmp_path / "results" / "default" / reference_dir.name / TASKS_LOG

    for rows in (first, second):
        code = _kill_when(_start(tmp_path), log, rows, at_checkpoint)
        assert code == -signal.SIGKILL, f"the run ended before it was killed at {rows}"
        assert len(read_task_log(log.parent)) >= rows

    finisher = _start(tmp_path)
    assert finisher.wait(timeout=300) == 0, finisher.stderr.read().decode()
    same_tasks(load_tasks(log.parent), reference)
    meta = read_metadata(log.parent)
    assert meta["status"] == "complete" and len(meta["segments"]) >= 3, (first, second)


def test_two_processes_never_write_one_run(tiny_config):
    cfg = tiny_config()
    run_dir = Path(cfg.results_root) / cfg.experiment_name / cfg.run_name
    with run_lock(run_dir), pytest.raises(RunInProgress, match=f"pid {os.getpid()}"):
        run(cfg)
    assert (run(cfg) / "tasks.parquet").exists(), "free again once the holder is done"


def test_a_kill_between_config_and_metadata_is_a_fresh_start(tiny_config):
    cfg = tiny_config()
    reference = load_tasks(run(cfg))
    run_dir = Path(cfg.results_root) / cfg.experiment_name / cfg.run_name
    for name in ("metadata.json", "tasks.parquet", TASKS_LOG):
        (run_dir / name).unlink()
    same_tasks(load_tasks(run(cfg)), reference)
    assert read_metadata(run_dir)["status"] == "complete"


def test_a_finished_run_drops_a_left_over_checkpoint(tiny_config, tmp_path):
    cfg = tiny_config()
    run_dir = run(cfg)
    (run_dir / checkpoint.CHECKPOINT_FILE).write_bytes(b"left by a kill after the final write")
    assert run(cfg) == run_dir
    assert not (run_dir / checkpoint.CHECKPOINT_FILE).exists()


@pytest.mark.parametrize("damage", ["empty", "half", "not a zip"])
def test_a_damaged_checkpoint_is_one_line_with_its_remedy(
    tiny_config, tmp_path, monkeypatch, damage
):
    cfg, run_dir = crashed_run(tiny_config, tmp_path, monkeypatch)
    saved = run_dir / checkpoint.CHECKPOINT_FILE
    whole = saved.read_bytes()
    saved.write_bytes(
        {"empty": b"", "half": whole[: len(whole) // 2], "not a zip": b"x" * 99}[damage]
    )
    with pytest.raises(DamagedRecord, match=r"checkpoint.npz: not a readable checkpoint .* "
                       r"rerun with checkpoint.resume=false"):  # fmt: skip
        run(cfg)
    overrides = ("checkpoint.every_tasks=10", "checkpoint.resume=false")
    assert len(load_tasks(run(tiny_config(*overrides, f"results_root={tmp_path}")))) == 5


def test_a_deleted_task_log_is_refused_with_its_remedy(tiny_config, tmp_path, monkeypatch):
    cfg, run_dir = crashed_run(tiny_config, tmp_path, monkeypatch)
    (run_dir / TASKS_LOG).unlink()
    with pytest.raises(DamagedRecord, match=r"holds 0 finished tasks but the checkpoint 3; "
                       r"rerun with checkpoint.resume=false"):  # fmt: skip
        run(cfg)


def test_a_deleted_checkpoint_is_refused_with_its_remedy(tiny_config, tmp_path, monkeypatch):
    """Four tasks in the log, a checkpoint written after the third (the phase boundary),
    then deleted: a silent start from task 0 would drop four finished tasks."""
    cfg, run_dir = crashed_run(tiny_config, tmp_path, monkeypatch)
    (run_dir / checkpoint.CHECKPOINT_FILE).unlink()
    with pytest.raises(DamagedRecord, match=r"4 finished tasks but no checkpoint \(one was "
                       r"written after task 3\); rerun with checkpoint.resume=false"):  # fmt: skip
        run(cfg)
    assert len(load_tasks(run_dir)) == 4, "the finished tasks are kept"


def test_a_run_killed_before_its_first_checkpoint_starts_over(tiny_config, tmp_path, monkeypatch):
    """Just inside the rule: a task in the log, but none after which a checkpoint was due
    (the first comes after task 3): the run starts over, as before."""
    cfg, run_dir = crashed_run(tiny_config, tmp_path, monkeypatch, at=3)
    assert len(task_lines(run_dir / TASKS_LOG)) == 2
    assert checkpoint.load(run_dir) is None
    assert len(load_tasks(run(cfg))) == 5


def test_invalid_metadata_is_refused_unless_no_task_is_lost(tiny_config, tmp_path, monkeypatch):
    cfg, run_dir = crashed_run(tiny_config, tmp_path, monkeypatch)
    (run_dir / "metadata.json").write_text('{"status": "runn')
    with pytest.raises(
        DamagedRecord, match=r"metadata.json is not valid JSON, .* rerun with force=true"
    ):
        run(cfg)
    (run_dir / TASKS_LOG).unlink()  # no finished task: nothing to lose, a fresh start
    assert len(load_tasks(run(cfg))) == 5


def test_an_unwritable_results_root_refuses_a_run_and_leaves_a_finished_one(
    tiny_config, tmp_path, monkeypatch
):
    """As on a read-only filesystem (simulated: this suite may run as root, whom chmod
    does not stop): a finished run's rerun is a no-op, a new run one line."""
    finished = tiny_config(f"results_root={tmp_path}")
    run_dir = run(finished)
    real_open, real_mkdir = open, Path.mkdir

    def read_only(path, *args, **kwargs):
        mode = args[0] if args else kwargs.get("mode", "r")
        if str(path).startswith(str(tmp_path)) and set(mode) & set("wax+"):
            raise PermissionError(30, "Read-only file system", str(path))
        return real_open(path, *args, **kwargs)

    def no_mkdir(self, *args, **kwargs):
        if str(self).startswith(str(tmp_path)) and not self.exists():
            raise PermissionError(30, "Read-only file system", str(self))
        return real_mkdir(self, *args, **kwargs)

    monkeypatch.setattr("builtins.open", read_only)
    monkeypatch.setattr(Path, "mkdir", no_mkdir)
    assert run(finished) == run_dir
    with pytest.raises(NotWritable, match=r"cannot be written \(Read-only file system\); "
                       r"choose a results_root you can write to"):  # fmt: skip
        run(tiny_config(f"results_root={tmp_path}", "seed=1"))


def test_a_resumed_run_counts_every_step_of_both_segments(tiny_config, tmp_path, monkeypatch):
    """total_steps and ms_per_step cover the tasks before the checkpoint too: the steps
    of every task in the record, summed independently here."""
    cfg, run_dir = crashed_run(tiny_config, tmp_path, monkeypatch)
    tasks = load_tasks(run(cfg))
    meta = read_metadata(run_dir)
    assert meta["total_steps"] == int(tasks.steps.sum())
    assert meta["ms_per_step"] == pytest.approx(1000 * meta["wall_s"] / meta["total_steps"])


def test_the_lock_file_is_removed_only_by_a_process_that_can_take_it(tmp_path):
    """A refused run's clean-up leaves another process's lock (and its directory) alone,
    and removes a lock no one holds."""
    held = tmp_path / "held"
    with run_lock(held):
        assert remove_if_free(held) is False
        assert (held / LOCK_FILE).exists()
    assert remove_if_free(held) is True and not (held / LOCK_FILE).exists()
    assert remove_if_free(tmp_path / "never") is True
