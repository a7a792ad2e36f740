"""Faults of run records and requests (#22 items 2 and 4-8): a finished record that lost
or broke its table is named, never taken as unrun; one line where a traceback came; no
leftovers; huge requests refused up front; a sweep goes on past a held point."""

import logging
import os
import subprocess
import sys
from pathlib import Path

import pytest
from conftest import TINY
from test_runner import run_cli

from neuroarm.config.validation import ConfigError
from neuroarm.recording import runner
from neuroarm.recording.listing import find_runs
from neuroarm.recording.lock import run_lock
from neuroarm.recording.records import CONFIG_FILE, TASKS_LOG, TASKS_TABLE, DamagedRecord
from neuroarm.recording.runner import run
from neuroarm.recording.size import MAX_STEPS_PER_TASK, MAX_TASKS, refuse_huge
from neuroarm.studies.common.staging import STAGING, remove_dead_staging
from neuroarm.studies.common.summary import summarize_runs


@pytest.fixture
def finished(tiny_config):
    cfg = tiny_config("record.plots=false")
    run_dir = run(cfg)
    (run_dir / TASKS_LOG).unlink()  # the committed layout: no task log beside the table
    return cfg, run_dir


def test_a_lost_table_makes_the_rerun_refuse_with_its_remedy(finished):
    cfg, run_dir = finished
    (run_dir / TASKS_TABLE).unlink()
    with pytest.raises(DamagedRecord, match=r"neither tasks.parquet nor tasks.jsonl.*force=true"):
        run(cfg)


def test_force_recomputes_a_record_that_lost_its_table(finished):
    cfg, run_dir = finished
    (run_dir / TASKS_TABLE).unlink()
    cfg.force = True
    assert (run(cfg) / TASKS_TABLE).exists()


def test_a_truncated_table_is_named_in_one_line_not_a_traceback(finished, caplog):
    cfg, run_dir = finished
    table = run_dir / TASKS_TABLE
    table.write_bytes(table.read_bytes()[:100])
    with pytest.raises(DamagedRecord, match=r"tasks.parquet: cannot be read"):
        run(cfg)
    with caplog.at_level(logging.WARNING):
        summary = summarize_runs(run_dir.parents[1])
    assert summary.empty
    [line] = [r.getMessage() for r in caplog.records if "damaged run record" in r.getMessage()]
    assert str(run_dir) in line and "\n" not in line


def test_an_empty_config_is_a_damaged_record_not_another_config(finished):
    cfg, run_dir = finished
    (run_dir / CONFIG_FILE).write_text("")
    with pytest.raises(DamagedRecord, match=r"config.yaml.*force=true"):
        run(cfg)


# --- #22 items 5-8: one line where a traceback came, no leftovers, huge runs, held points


def test_a_results_root_that_is_a_file_is_one_line_and_status_5(tmp_path):
    (tmp_path / "results").write_text("not a directory")
    result = run_cli(*TINY, "results_root=results", cwd=tmp_path)
    assert result.returncode == 5, result.stderr
    [line] = result.stderr.strip().splitlines()
    assert line.startswith("neuroarm: ") and "not a directory" in line and "results_root" in line


def test_the_staging_folder_of_a_killed_build_is_removed_and_a_live_ones_kept(tmp_path):
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    (tmp_path / f"{STAGING}{dead.pid}-abc").mkdir()
    (tmp_path / f"{STAGING}{os.getpid()}-def").mkdir()
    remove_dead_staging(tmp_path)
    assert [p.name for p in tmp_path.iterdir()] == [f"{STAGING}{os.getpid()}-def"]


def test_a_refused_nested_experiment_name_leaves_no_folder(tiny_config, tmp_path):
    cfg = tiny_config("experiment_name=a/b", "n_neurons=-5")
    (Path(cfg.results_root) / "a" / "b" / cfg.run_name).mkdir(parents=True)  # as Hydra does
    with pytest.raises(ConfigError):
        run(cfg)
    assert not (Path(cfg.results_root) / "a").exists()


def test_a_huge_request_is_refused_before_anything_is_built(tiny_config, monkeypatch):
    def never(*args, **kwargs):
        raise AssertionError("nothing may be built")

    monkeypatch.setattr(runner, "build", never)
    cfg = tiny_config("task.n_test_tasks=100000000")
    with pytest.raises(ConfigError, match=r"100000003 tasks .* MiB .*set allow_huge=true"):
        run(cfg)


@pytest.mark.parametrize(("tasks", "refused"), [(MAX_TASKS, False), (MAX_TASKS + 1, True)])
def test_the_size_limit_at_its_threshold(tiny_config, tasks, refused):
    # TINY: 1 training cycle over 3 targets, so n_test_tasks = tasks - 3
    cfg = tiny_config(f"task.n_test_tasks={tasks - 3}")
    if refused:
        with pytest.raises(ConfigError):
            refuse_huge(cfg)
        cfg.allow_huge = True
    refuse_huge(cfg)


def test_a_sweep_skips_a_point_another_process_holds_and_goes_on(tmp_path, compose_config):
    results = tmp_path / "results"
    held = compose_config(*TINY, "n_neurons=30", f"results_root={results}", "experiment_name=sweep")
    with run_lock(Path(held.results_root) / "sweep" / held.run_name):
        result = run_cli("-m", "n_neurons=30,40", *TINY[1:], "experiment_name=sweep", cwd=tmp_path)
    assert result.returncode == 3, result.stderr  # its own status, once the rest is done
    assert sorted(find_runs(results, "sweep").n_neurons) == [40]
    assert "neuroarm: skipped: " in result.stderr
    assert "the sweep skipped 1 point(s) another process holds" in result.stderr


def test_a_parallel_sweep_that_skipped_a_point_exits_3(tmp_path, compose_config):
    """Under joblib the jobs run in worker processes; the sweep still knows what they
    skipped. A sweep that skipped nothing exits 0 (just outside the rule)."""
    results = tmp_path / "results"
    held = compose_config(*TINY, "n_neurons=30", f"results_root={results}", "experiment_name=par")
    parallel = ("hydra/launcher=joblib", "hydra.launcher.n_jobs=2", "adaptation.threads=1")
    with run_lock(Path(held.results_root) / "par" / held.run_name):
        result = run_cli("-m", "n_neurons=30,40", *TINY[1:], "experiment_name=par", *parallel,
                         cwd=tmp_path)  # fmt: skip
    assert result.returncode == 3, result.stderr
    assert "the sweep skipped 1 point(s) another process holds (rerun" in result.stderr
    again = run_cli("-m", "n_neurons=30,40", *TINY[1:], "experiment_name=par", *parallel,
                    cwd=tmp_path)  # fmt: skip
    assert again.returncode == 0, again.stderr
    assert sorted(find_runs(results, "par").n_neurons) == [30, 40]


def test_a_refused_run_under_a_dotted_results_root_leaves_no_folder(tiny_config, tmp_path):
    """results_root=x/../y: making the run directory makes x too; a refusal removes it,
    the run's folders and the results root Hydra made for it."""
    root = tmp_path / "x" / ".." / "y"
    cfg = tiny_config(f"results_root={root}", "n_neurons=-5")
    (root / cfg.experiment_name / cfg.run_name).mkdir(parents=True)  # as Hydra does
    with pytest.raises(ConfigError):
        run(cfg)
    assert not (tmp_path / "x").exists()
    assert not (tmp_path / "y").exists()


def test_two_task_tables_differ_only_where_a_value_differs():
    from synthetic import task_table

    from neuroarm.recording.same_tasks import task_differences

    ours = task_table([900, 2000], [700, 650])
    theirs = ours.copy()
    theirs["wall_s"] = 5.0  # another machine's speed is not a difference
    assert task_differences(ours, theirs) == []
    theirs.loc[3, "steps"] = 651.0
    theirs.at[1, "target_xyz"] = [0.0, 0.0, 0.5000001]
    assert task_differences(ours, theirs) == [
        "target_xyz: 1 tasks differ, the first task 1 ((0.0, 0.0, 0.5) against "
        "(0.0, 0.0, 0.5000001))",
        "steps: 1 tasks differ, the first task 3 (650.0 against 651.0)",
    ]
    assert task_differences(ours, theirs.iloc[:3])[0].startswith("columns or lengths differ")


@pytest.mark.parametrize(
    ("damage", "message"),
    [
        ("delete metadata", "metadata.json is missing"),
        ("conflict markers", "metadata.json is not valid JSON"),
        ("a list", "metadata.json is not a run's metadata"),
        ("no status", "metadata.json has no status"),
        ("delete config", "holds finished tasks but no config.yaml"),
    ],
)
def test_a_finished_record_with_damaged_metadata_or_config_is_never_recomputed(
    finished, damage, message
):
    """The committed layout (config.yaml, metadata.json, tasks.parquet): any of its files
    damaged or gone is a refusal naming it, and the table is left as it was."""
    cfg, run_dir = finished
    table = (run_dir / TASKS_TABLE).read_bytes()
    metadata = run_dir / "metadata.json"
    text = metadata.read_text()
    if damage == "delete metadata":
        metadata.unlink()
    elif damage == "conflict markers":
        metadata.write_text("<<<<<<< HEAD\n" + text + "=======\n{}\n>>>>>>> other\n")
    elif damage == "a list":
        metadata.write_text("[]")
    elif damage == "no status":
        metadata.write_text(text.replace('"status"', '"state"'))
    else:
        (run_dir / CONFIG_FILE).unlink()
    with pytest.raises(DamagedRecord, match=message):
        run(cfg)
    assert (run_dir / TASKS_TABLE).read_bytes() == table


def test_a_damaged_metadata_is_one_line_and_status_4_on_the_command_line(tmp_path):
    root = tmp_path / "r"
    args = [*TINY, f"results_root={root}", "record.plots=false"]
    assert run_cli(*args, cwd=tmp_path).returncode == 0
    (metadata,) = root.glob("*/*/metadata.json")
    metadata.write_text("[]")
    done = run_cli(*args, cwd=tmp_path)
    assert done.returncode == 4, done.stderr
    assert done.stderr.strip().count("\n") == 0 and "not a run's metadata" in done.stderr


def test_force_recomputes_a_record_with_damaged_metadata(finished):
    cfg, run_dir = finished
    (run_dir / "metadata.json").write_text("[]")
    cfg.force = True
    assert (run(cfg) / TASKS_TABLE).exists()


@pytest.mark.parametrize(
    ("max_steps", "refused"), [(MAX_STEPS_PER_TASK, False), (MAX_STEPS_PER_TASK + 1, True)]
)
def test_the_timeout_limit_at_its_threshold(tiny_config, max_steps, refused):
    cfg = tiny_config(f"task.max_steps={max_steps}", "arm.input_scaling.mode=calibrate")
    if refused:
        # TINY: 3 + 2 tasks; 3 targets x 1 calibration cycle of 100001 states of 200 bytes
        with pytest.raises(ConfigError, match=r"allows up to 500005 steps; the calibration "
                           r"visit alone records up to 57 MiB"):  # fmt: skip
            refuse_huge(cfg)
        cfg.allow_huge = True
    refuse_huge(cfg)


def test_an_absurd_timeout_is_one_line_before_anything_runs(tmp_path):
    done = run_cli(*TINY, "task.max_steps=100000000000", f"results_root={tmp_path / 'r'}",
                   cwd=tmp_path)  # fmt: skip
    assert done.returncode == 2 and "task.max_steps=100000000000" in done.stderr
    assert not (tmp_path / "r").exists() or not any((tmp_path / "r").rglob("metadata.json"))


@pytest.mark.parametrize("root", ["", " "])
def test_an_empty_results_root_is_refused(tmp_path, root):
    done = run_cli(*TINY, f"results_root='{root}'", cwd=tmp_path)
    assert done.returncode == 2 and "results_root" in done.stderr, done.stderr
    assert list(tmp_path.iterdir()) == []
    assert not Path("/default").exists()  # Hydra's "${results_root}/default/..." at "/"


def _copy_record(run_dir: Path, root: Path) -> Path:
    """The committed layout of ``run_dir`` (its three small files) under ``root``."""
    copy = root / run_dir.parent.name / run_dir.name
    copy.mkdir(parents=True)
    for name in (CONFIG_FILE, "metadata.json", TASKS_TABLE):
        (copy / name).write_bytes((run_dir / name).read_bytes())
    return copy


@pytest.mark.parametrize(
    ("damage", "why"),
    [
        (None, None),
        (lambda d: (d / "metadata.json").write_text("<<<<<<< HEAD\n"), "is not valid JSON"),
        (lambda d: (d / "metadata.json").write_text("[]"), "is not a run's metadata"),
        (lambda d: (d / "metadata.json").write_text("{}"), "metadata.json has no status"),
        (lambda d: (d / "metadata.json").unlink(), "tasks.parquet without metadata.json"),
        (lambda d: (d / CONFIG_FILE).write_text(""), "empty or missing config.yaml"),
        (lambda d: (d / TASKS_TABLE).unlink(), "without its tasks.parquet"),
        (lambda d: (d / TASKS_TABLE).write_bytes(b"PAR1 not a table"), "cannot be read"),
    ],
)
def test_every_damage_of_a_committed_record_is_named(finished, tmp_path, damage, why):
    from neuroarm.recording.damage import damaged_records

    record = _copy_record(finished[1], tmp_path / "root")
    if damage is not None:
        damage(record)
    found = damaged_records(tmp_path / "root")
    assert [w for _, w in found if why in w] == ([] if why is None else [found[0][1]])
    assert len(found) == (0 if why is None else 1)


def test_an_unfinished_run_is_not_damaged(finished, tmp_path):
    import json

    from neuroarm.recording.damage import damaged_records

    record = _copy_record(finished[1], tmp_path / "root")
    meta = json.loads((record / "metadata.json").read_text())
    (record / "metadata.json").write_text(json.dumps({**meta, "status": "running"}))
    (record / TASKS_TABLE).unlink()
    assert damaged_records(tmp_path / "root") == []


def test_the_report_refuses_a_damaged_record_unless_told_to_skip(finished, tmp_path):
    """make figures over a root with a damaged record: one line naming it and status 4
    before anything is written; skip_damaged=true writes the report without it."""
    from conftest import ROOT

    root = tmp_path / "root"
    record = _copy_record(finished[1], root)
    (record / "metadata.json").write_text("<<<<<<< HEAD\n")
    args = [sys.executable, str(ROOT / "analysis/make_figures.py"), f"results_root={root}",
            f"readings.results_root={root}", f"controllers.results_root={root}",
            f"out_dir={tmp_path / 'out'}", "outputs=[precision]"]  # fmt: skip
    refused = subprocess.run(args, capture_output=True, text=True, cwd=tmp_path, timeout=300)
    assert refused.returncode == 4, refused.stderr
    assert refused.stderr.strip().count("\n") == 0
    assert f"damaged run record {record}: metadata.json is not valid JSON" in refused.stderr
    assert not any((tmp_path / "out").rglob("*.*")), "nothing written"
    skipped = subprocess.run([*args, "skip_damaged=true"], capture_output=True, text=True,
                             cwd=tmp_path, timeout=300)  # fmt: skip
    assert skipped.returncode == 0, skipped.stderr
