"""Record files parsed once and kept by content (neuroarm.recording.parsed_cache): a kept parse
is the parse itself, an edited record is parsed anew, a damaged one is refused every
time, and a broken or unwritable cache only costs a parse."""

import pandas as pd
import pytest
from omegaconf import OmegaConf
from synthetic import task_table

from neuroarm.recording import held_tables, listing, parsed_cache
from neuroarm.recording.listing import find_runs
from neuroarm.recording.record_configs import read_config
from neuroarm.recording.records import CONFIG_FILE, TASKS_TABLE, DamagedRecord, load_tasks

CONFIG = "seed: 3\nlearning_rate: 5.0e-05\ntask: {max_steps: 2000}\narm: {joints: [0, 1]}\n"


@pytest.fixture
def record(tmp_path, monkeypatch):
    monkeypatch.setattr(parsed_cache, "CACHE", tmp_path / "cache")
    monkeypatch.setattr(held_tables, "_TABLES", {})  # nothing held from another test
    run = tmp_path / "runs" / "exp" / "run"
    run.mkdir(parents=True)
    (run / CONFIG_FILE).write_text(CONFIG)
    task_table([100, 2000, 300], [250, 400]).to_parquet(run / TASKS_TABLE)
    return run


def kept_files(run):
    return sorted((run.parents[2] / "cache").rglob("*.pkl"))


def another_process():
    """What a new process holds: nothing parsed in this one (the kept files stay)."""
    held_tables._TABLES.clear()


def test_a_kept_parse_is_the_parse_itself(record):
    cold_tasks, cold_config = load_tasks(record), read_config(record)
    # the task table, the config, and the config as plain data (the table's schema bound)
    assert sorted(p.parent.name for p in kept_files(record)) == [
        "configs", "plain_configs", "tasks"
    ]  # fmt: skip
    another_process()
    warm_tasks, warm_config = load_tasks(record), read_config(record)
    pd.testing.assert_frame_equal(warm_tasks, cold_tasks, check_exact=True)
    assert list(warm_tasks.dtypes) == list(cold_tasks.dtypes)
    assert OmegaConf.to_container(warm_config) == OmegaConf.to_container(cold_config)
    assert OmegaConf.to_container(warm_config) == OmegaConf.to_container(
        OmegaConf.load(record / CONFIG_FILE)
    )
    assert warm_config.learning_rate == 5e-05  # a float, as OmegaConf reads it
    warm_tasks.loc[0, "steps"] = -1  # each read is a fresh copy
    assert load_tasks(record).loc[0, "steps"] == 100


def test_an_edited_record_is_parsed_anew(record):
    read_config(record), load_tasks(record)
    (record / CONFIG_FILE).write_text(CONFIG.replace("seed: 3", "seed: 4"))
    task_table([100, 2000, 300], [250, 401]).to_parquet(record / TASKS_TABLE)
    assert read_config(record).seed == 4
    assert load_tasks(record).steps.iloc[-1] == 401


def test_a_damaged_table_is_refused_every_time_and_never_kept(record):
    bad = task_table([100, 2000, 300], [250, 400])
    bad.loc[1, "steps"] = -5
    bad.to_parquet(record / TASKS_TABLE)
    for _ in range(2):
        with pytest.raises(DamagedRecord, match="steps"):
            load_tasks(record)
    assert not any("tasks" in p.parent.name for p in kept_files(record))


def test_a_broken_kept_file_is_parsed_again(record):
    expected = load_tasks(record)
    for path in kept_files(record):
        path.write_bytes(b"not a pickle")
    another_process()
    pd.testing.assert_frame_equal(load_tasks(record), expected, check_exact=True)


def test_an_unwritable_cache_only_costs_a_parse(record, monkeypatch):
    blocker = record.parents[2] / "file"
    blocker.write_text("")
    monkeypatch.setattr(parsed_cache, "CACHE", blocker / "cache")  # under a file
    assert read_config(record).seed == 3
    assert len(load_tasks(record)) == 5


def test_a_held_table_is_the_parse_and_its_arrays_are_read_only(record):
    cold = load_tasks(record)
    held = load_tasks(record)
    pd.testing.assert_frame_equal(held, cold, check_exact=True)
    assert list(held.target_xyz.iloc[0]) == [0.0, 0.0, 0.5]
    with pytest.raises(ValueError, match="read-only"):
        held.target_xyz.iloc[0][0] = 9.0  # shared by every copy: no reader may change it
    held.loc[0, "steps"] = -1  # a copy's own columns are its own
    assert load_tasks(record).loc[0, "steps"] == 100


def test_a_kept_table_keeps_every_digit_of_its_targets(record):
    table = task_table([100, 2000, 300], [250, 400])
    table["target_xyz"] = [[0.1234567891234, 0.2, 0.3 + i * 1e-13] for i in range(len(table))]
    table.to_parquet(record / TASKS_TABLE)
    load_tasks(record)
    another_process()
    warm = load_tasks(record)
    assert [list(v) for v in warm.target_xyz] == [list(v) for v in table.target_xyz]


def test_listing_the_runs_again_sees_a_new_record_and_an_edited_one(record, monkeypatch):
    monkeypatch.setattr(listing, "_FOUND", {})
    (record / "metadata.json").write_text('{"status": "running"}')
    root = record.parents[1]
    first = find_runs(root)
    assert list(first.status) == ["running"]
    first.loc[0, "status"] = "changed by a reader"  # a copy
    assert list(find_runs(root).status) == ["running"]
    (record / "metadata.json").write_text('{"status": "complete"}')
    other = record.parent / "other"
    other.mkdir()
    (other / "metadata.json").write_text('{"status": "running"}')
    assert list(find_runs(root).run_name) == ["other", "run"]
    assert list(find_runs(root).status) == ["running", "complete"]
