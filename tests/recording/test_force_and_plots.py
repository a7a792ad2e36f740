"""``force=true`` replaces a finished record only once the new run has finished, and the
plots are part of a finished record: a rerun writes the ones that are missing."""

import hashlib
import logging
import shutil
from pathlib import Path

import pytest

import neuroarm.recording.execute
from neuroarm.api import write_plots
from neuroarm.recording import replacement
from neuroarm.recording.damage import damaged_records
from neuroarm.recording.listing import find_runs
from neuroarm.recording.records import RUN_PLOTS, load_tasks, read_metadata
from neuroarm.recording.runner import run
from neuroarm.studies.common.catalogue import catalogue

FIXED = "run_name=fixed"  # both configs of a test write one run directory


def _digests(run_dir: Path) -> dict[str, str]:
    """sha256 of every file of the record (plots included), by name."""
    return {
        p.name: hashlib.sha256(p.read_bytes()).hexdigest()
        for p in sorted(run_dir.iterdir())
        if p.is_file() and p.name != ".lock"
    }


def _interrupt_at_task(monkeypatch: pytest.MonkeyPatch, n: int) -> None:
    """Ctrl-C (a KeyboardInterrupt) as the run starts its ``n``-th task."""
    perform = neuroarm.recording.execute.perform
    calls = []

    def interrupted(*args, **kwargs):
        calls.append(1)
        if len(calls) == n:
            raise KeyboardInterrupt
        return perform(*args, **kwargs)

    monkeypatch.setattr(neuroarm.recording.execute, "perform", interrupted)


def test_an_interrupted_forced_run_leaves_the_old_record_whole(tiny_config, monkeypatch):
    old = run(tiny_config(FIXED), after_run=write_plots)
    before = _digests(old)
    assert {*RUN_PLOTS, "tasks.parquet", "metadata.json", "config.yaml"} <= set(before)
    _interrupt_at_task(monkeypatch, 3)
    with pytest.raises(KeyboardInterrupt):
        run(tiny_config(FIXED, "seed=7", "force=true"), after_run=write_plots)
    assert _digests(old) == before, "the old record was touched by the unfinished run"
    assert read_metadata(old)["seed"] == 0
    results = old.parents[1]
    assert len(find_runs(results)) == 1, "the unfinished replacement is not a record"
    assert damaged_records(results) == []
    assert len(catalogue(results)) == 1


def test_a_finished_forced_run_replaces_the_record_and_leaves_nothing_beside(tiny_config):
    old = run(tiny_config(FIXED), after_run=write_plots)
    old_tasks = load_tasks(old)
    new = run(tiny_config(FIXED, "seed=7", "force=true"), after_run=write_plots)
    assert new == old
    assert read_metadata(new)["seed"] == 7
    assert not load_tasks(new).target_xyz.equals(old_tasks.target_xyz)
    assert {*RUN_PLOTS} <= {p.name for p in new.iterdir()}
    assert sorted(p.name for p in new.parent.iterdir()) == ["fixed"], "no staging left"


def test_force_after_an_interrupted_force_starts_the_replacement_again(tiny_config, monkeypatch):
    old = run(tiny_config(FIXED, "record.plots=false"))
    with monkeypatch.context() as patch:
        _interrupt_at_task(patch, 2)
        with pytest.raises(KeyboardInterrupt):
            run(tiny_config(FIXED, "record.plots=false", "seed=7", "force=true"))
    new = run(tiny_config(FIXED, "record.plots=false", "seed=7", "force=true"))
    assert read_metadata(new)["seed"] == 7 and read_metadata(new)["status"] == "complete"
    assert len(load_tasks(new)) == len(load_tasks(old))
    assert sorted(p.name for p in new.parent.iterdir()) == ["fixed"]


def _finished_copy(source: Path, where: Path) -> Path:
    shutil.copytree(source, where)
    return where


@pytest.mark.parametrize("new_finished", [True, False])
def test_a_swap_cut_between_its_two_renames_is_completed_or_undone(
    tiny_config, tmp_path, new_finished
):
    """Killed after the old record moved aside and before the new one moved in: the next
    start puts the finished new record in place, or the old one back."""
    old = run(tiny_config(FIXED, "record.plots=false"))
    new_source = run(tiny_config("record.plots=false", "seed=7"))
    aside = _finished_copy(old, replacement.aside_dir(old))
    staging = _finished_copy(new_source, replacement.staging_dir(old))
    if not new_finished:
        (staging / "metadata.json").write_text('{"status": "running"}')
    shutil.rmtree(old)
    old.mkdir()  # Hydra makes the run directory before the job starts
    replacement.recover(old)
    assert read_metadata(old)["seed"] == (7 if new_finished else 0)
    assert not aside.exists()
    assert staging.exists() == (not new_finished)


def test_a_rerun_writes_the_plots_a_finished_record_lacks(tiny_config, caplog):
    run_dir = run(tiny_config(), after_run=write_plots)
    plots = {name: (run_dir / name).read_bytes() for name in RUN_PLOTS}
    (run_dir / RUN_PLOTS[0]).unlink()
    with caplog.at_level(logging.INFO):
        again = run(tiny_config(), after_run=write_plots)
    assert again == run_dir
    assert all((run_dir / name).exists() for name in RUN_PLOTS)
    assert (run_dir / RUN_PLOTS[0]).read_bytes() == plots[RUN_PLOTS[0]], "the same plot"
    said = [r.getMessage() for r in caplog.records if "missing plots" in r.getMessage()]
    assert len(said) == 1 and RUN_PLOTS[0] in said[0], said


def test_a_rerun_of_a_record_with_its_plots_writes_none(tiny_config, caplog):
    run_dir = run(tiny_config(), after_run=write_plots)
    stamps = {name: (run_dir / name).stat().st_mtime_ns for name in RUN_PLOTS}
    with caplog.at_level(logging.INFO):
        run(tiny_config(), after_run=write_plots)
    assert {name: (run_dir / name).stat().st_mtime_ns for name in RUN_PLOTS} == stamps
    assert not [r for r in caplog.records if "missing plots" in r.getMessage()]


def test_a_record_without_plots_asked_for_none_gets_none(tiny_config):
    run_dir = run(tiny_config("record.plots=false"), after_run=write_plots)
    run(tiny_config("record.plots=false"), after_run=write_plots)
    assert not any((run_dir / name).exists() for name in RUN_PLOTS)


@pytest.mark.parametrize("max_steps", [300, 450])
def test_a_runs_learning_curve_spans_its_own_timeout(tiny_config, monkeypatch, max_steps):
    """The curve's steps axis ends at the record's task.max_steps (x 1.05), not at the
    paper's 2000."""
    import matplotlib.figure

    limits = []
    save = matplotlib.figure.Figure.savefig

    def saved(figure, *args, **kwargs):
        limits.append(figure.axes[0].get_ylim()[1])
        return save(figure, *args, **kwargs)

    monkeypatch.setattr(matplotlib.figure.Figure, "savefig", saved)
    run(tiny_config(f"task.max_steps={max_steps}"), after_run=write_plots)
    assert limits[0] == pytest.approx(max_steps * 1.05)
