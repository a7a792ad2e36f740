"""The Python API without Hydra's command line: the docs' five-line script gives the
command line's task table for the same overrides, and the targets and schedule it draws
are the run's."""

import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import neuroarm
from neuroarm.recording.listing import find_runs
from neuroarm.recording.records import load_tasks, read_metadata
from neuroarm.recording.same_tasks import task_differences

ROOT = Path(__file__).resolve().parents[1]
PAGE = ROOT / "docs" / "how-to" / "python-api.md"


def _blocks() -> list[str]:
    return re.findall(r"```python\n(.*?)```", PAGE.read_text(), flags=re.S)


def test_the_five_line_script_gives_the_command_lines_task_table(tmp_path, monkeypatch):
    script = _blocks()[0]
    assert len(script.strip().splitlines()) <= 5 + 1  # five lines and a blank one
    monkeypatch.chdir(tmp_path)
    namespace: dict = {}
    exec(compile(script, str(PAGE), "exec"), namespace)
    cli = subprocess.run(
        [sys.executable, str(ROOT / "reproduce" / "run.py"), "+experiment=smoke", "seed=1",
         f"results_root={tmp_path / 'cli'}"],
        capture_output=True, text=True, check=False, timeout=600,
    )  # fmt: skip
    assert cli.returncode == 0, cli.stderr
    [cli_run] = find_runs(tmp_path / "cli").run_dir
    assert task_differences(namespace["tasks"], load_tasks(cli_run)) == []
    assert (tmp_path / "results" / "smoke" / cli_run.name).is_dir(), "the same run name"


def test_the_second_block_runs(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    exec(compile(_blocks()[1], str(PAGE), "exec"), {})


def test_keywords_are_the_overrides_they_name():
    by_text = neuroarm.compose("n_neurons=2500", "load=point_mass", "task.max_steps=4000")
    by_keyword = neuroarm.compose(n_neurons=2500, load="point_mass", **{"task.max_steps": 4000})
    assert by_keyword == by_text
    assert neuroarm.compose(**{"task.target_seed": None}).task.target_seed is None
    assert neuroarm.compose(**{"guards.torque_limits": True}).guards.torque_limits is True


def test_the_targets_and_schedule_are_the_runs(tmp_path):
    cfg = neuroarm.compose(
        n_neurons=50, seed=4, results_root=tmp_path, **{"adaptation.n_ensembles": 2,
        "task.train_cycles": 1, "task.n_test_tasks": 3, "task.max_steps": 300,
        "record.plots": False},
    )  # fmt: skip
    run_dir = neuroarm.run(cfg)
    np.testing.assert_array_equal(neuroarm.targets(cfg), read_metadata(run_dir)["targets_xyz"])
    recorded = load_tasks(run_dir)
    drawn = neuroarm.schedule(cfg)
    assert [(t.phase, t.task, t.cycle, t.target) for t in drawn] == list(
        recorded[["phase", "task", "cycle", "target"]].itertuples(index=False, name=None)
    )


def test_one_config_or_strings_not_both():
    with pytest.raises(TypeError, match="not both"):
        neuroarm.run(neuroarm.compose(), "seed=1")


def test_compose_works_inside_a_running_hydra_app_and_leaves_it_as_it_was():
    """make figures (a Hydra app) composes the default config when a reading has no runs;
    Hydra's compose API alone would refuse ("GlobalHydra is already initialized")."""
    from hydra import initialize_config_dir
    from hydra.core.global_hydra import GlobalHydra

    from neuroarm.config.compose import CONF

    with initialize_config_dir(config_dir=str(CONF), version_base="1.3"):
        running = GlobalHydra.instance().hydra
        assert neuroarm.compose("seed=4").seed == 4
        assert GlobalHydra.instance().hydra is running
    assert not GlobalHydra.instance().is_initialized()
