"""The record schema (neuroarm.recording.schema): each fault a hand-edited or damaged record can
carry is refused by the table check, by load_tasks, by the reports' damage scan and by the
run's resume, in one line; a good table passes."""

import json
import math

import pandas as pd
import pytest
from omegaconf import OmegaConf
from synthetic import task_table

from neuroarm.recording import schema
from neuroarm.recording.damage import damage_of
from neuroarm.recording.recorder import RunRecorder
from neuroarm.recording.records import (
    CONFIG_FILE,
    METADATA_FILE,
    TASKS_LOG,
    TASKS_TABLE,
    DamagedRecord,
    load_tasks,
)
from neuroarm.recording.runner import run


def good():
    return task_table([100, 2000, 300], [250, 400])


def test_a_good_table_passes():
    assert schema.table_problem(good(), 2000) is None


def edited(change):
    tasks = good()
    change(tasks)
    return tasks


def step_at(row, value):
    return lambda t: t.__setitem__("steps", t.steps.where(t.index != row, value))


def column(name, values):
    return lambda t: t.__setitem__(name, values)


XYZ = [[0, 0, 0.5]] * 4
PHASE_SWAP = pd.DataFrame({"phase": ["train", "train", "test", "train", "test"],
                           "task": [0, 1, 0, 2, 1], "cycle": [0, 0, -1, 0, -1]})  # fmt: skip


@pytest.mark.parametrize(
    "change, words",
    [
        (step_at(3, math.nan), "'steps': a value is missing"),
        (step_at(3, math.inf), "steps: a finite number"),
        (step_at(3, -5.0), "greater_than_or_equal_to(1)"),
        (step_at(3, 0.0), "greater_than_or_equal_to(1)"),
        (step_at(3, 2001.0), "less_than_or_equal_to(2000)"),
        (column("task", [0, 1, 2, 0.5, 1]), "task: a whole number"),
        (column("task", [0, 1, 3, 0, 1]), "task counts 0, 1, 2"),
        (column("task", [0, 1, 1, 0, 1]), "a task appears twice in its phase"),
        (lambda t: t.update(PHASE_SWAP), "training task comes before"),
        (column("phase", ["train", "train", "train", "test", "rest"]), "isin"),
        (column("cycle", [0, 0, 0, 0, -1]), "a test task's -1"),
        (column("target_xyz", [*XYZ, [0, 0]]), "three finite"),
        (column("target_xyz", [*XYZ, [0, 0, math.inf]]), "three finite"),
        (column("final_error", [0.01, math.nan, 0.01, 0.01, 0.01]), "final_error is finite"),
        (column("wall_s", [0.1, -1.0, 0.1, 0.1, 0.1]), "greater_than_or_equal_to(0)"),
    ],
)
def test_each_fault_is_named(change, words):
    problem = schema.table_problem(edited(change), 2000)
    assert problem is not None and words in problem and "\n" not in problem


def test_a_missing_column_is_named():
    problem = schema.table_problem(good().drop(columns="final_error"), 2000)
    assert problem.startswith("a column every record holds is missing") and "final_error" in problem


def test_a_repeated_row_is_refused():
    tasks = good()
    doubled = pd.concat([tasks.iloc[:4], tasks.iloc[3:]], ignore_index=True)
    assert schema.table_problem(doubled, 2000) is not None


def test_a_diverged_tasks_error_may_be_nan():
    tasks = good()
    tasks.loc[4, ["diverged", "final_error"]] = [True, math.nan]
    assert schema.table_problem(tasks, 2000) is None


def test_steps_at_the_bounds():
    tasks = good()
    tasks.loc[0, "steps"], tasks.loc[1, "steps"] = 1.0, 2000.0
    assert schema.table_problem(tasks, 2000) is None
    assert schema.table_problem(tasks, 1999) is not None
    assert schema.table_problem(tasks, None) is None  # no upper bound known


CONFIG = {"seed": 3, "n_targets": 4, "n_neurons": 5000, "experiment_name": "fig4_target_count",
          "learning_rate": 5e-5, "profile": "paper"}  # fmt: skip


@pytest.mark.parametrize(
    "metadata, n_tasks, words",
    [
        ({**CONFIG, "run_name": "r"}, 5, None),
        ({**CONFIG, "n_targets": 6}, 5, "n_targets=6 where config.yaml has 4"),
        ({**CONFIG, "seed": 4}, 5, "seed=4"),
        ({**CONFIG, "learning_rate": 5.0001e-5}, 5, "learning_rate"),
        ({**CONFIG, "run_name": "other"}, 5, "names the run 'other'"),
        ({**CONFIG, "n_tasks": 6}, 5, "n_tasks=6 where the task table has 5"),
        ({"status": "complete"}, 5, None),  # a key it lacks is not compared
    ],
)
def test_metadata_must_agree_with_its_config(metadata, n_tasks, words):
    problem = schema.metadata_problem(metadata, OmegaConf.create(CONFIG), "r", n_tasks)
    assert problem is None if words is None else words in problem


@pytest.fixture
def finished(tiny_config):
    cfg = tiny_config("record.plots=false")
    return cfg, run(cfg)


def rewrite_table(run_dir, change):
    change(pd.read_parquet(run_dir / TASKS_TABLE)).to_parquet(run_dir / TASKS_TABLE)


def test_a_nan_step_in_a_finished_record_is_refused_everywhere(finished):
    cfg, run_dir = finished
    rewrite_table(run_dir, lambda t: t.assign(steps=t.steps.astype(float).where(t.index != 1)))
    with pytest.raises(DamagedRecord, match=r"tasks.parquet: .*steps.*force=true"):
        load_tasks(run_dir)
    assert "tasks.parquet: " in damage_of(run_dir)
    with pytest.raises(DamagedRecord, match="steps"):
        run(cfg)  # the rerun finds a finished record it cannot trust


def test_metadata_edited_against_its_config_is_a_damaged_record(finished):
    _, run_dir = finished
    metadata = json.loads((run_dir / METADATA_FILE).read_text())
    n_targets = OmegaConf.load(run_dir / CONFIG_FILE).n_targets
    (run_dir / METADATA_FILE).write_text(json.dumps({**metadata, "n_targets": n_targets + 2}))
    assert damage_of(run_dir).startswith(f"metadata.json has n_targets={n_targets + 2}")


def test_a_duplicated_log_line_is_refused_at_resume(tmp_path):
    config = "task:\n  max_steps: 2000\n"
    recorder = RunRecorder(tmp_path, config, {})
    lines = [json.dumps(row) for row in good().to_dict("records")]
    (tmp_path / TASKS_LOG).write_text("\n".join([lines[0], lines[1], lines[1], lines[2]]) + "\n")
    recorder._log.close()
    with pytest.raises(DamagedRecord, match=r"tasks.jsonl: .*force=true"):
        RunRecorder(tmp_path, config, {}, keep_tasks=3)


def test_a_broken_log_is_never_finished_into_a_table(tmp_path):
    recorder = RunRecorder(tmp_path, "task:\n  max_steps: 2000\n", {})
    for row in edited(lambda t: t.__setitem__("task", [0, 1, 1, 0, 1])).to_dict("records"):
        recorder._log.write(json.dumps(row) + "\n")
    with pytest.raises(DamagedRecord, match="task"):
        recorder.finish()
    assert not (tmp_path / TASKS_TABLE).exists()


def test_a_valid_table_is_remembered_by_content_and_a_broken_one_never(tmp_path, monkeypatch):
    monkeypatch.setattr(schema, "CACHE", tmp_path / "cache")
    monkeypatch.setattr(schema, "_CHECKED", {})
    table = tmp_path / TASKS_TABLE
    good().to_parquet(table)
    reads = []

    def read():
        reads.append(1)
        return pd.read_parquet(table)

    assert schema.checked_problem(table, read, 2000) is None
    monkeypatch.setattr(schema, "_CHECKED", {})  # a new process
    assert schema.checked_problem(table, read, 2000) is None
    assert len(reads) == 1, "the second process trusts the marker and reads nothing"
    assert schema.checked_problem(table, read, 1999) is not None  # another bound: checked anew
    assert len(reads) == 2
    broken = edited(step_at(2, 5000.0))
    broken.to_parquet(table)
    monkeypatch.setattr(schema, "_CHECKED", {})
    assert "less_than_or_equal_to(2000)" in schema.checked_problem(table, read, 2000)
    monkeypatch.setattr(schema, "_CHECKED", {})
    assert schema.checked_problem(table, read, 2000) is not None, "never remembered as valid"
