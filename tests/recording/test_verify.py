"""neuroarm verify (src/neuroarm/data/verify_rule.md): the committed short record
rerun exactly, a record edited by hand refused, and the tolerance rule at its edges."""

import importlib.util
import json
import shutil
import subprocess
import sys
from collections import Counter
from pathlib import Path

import pandas as pd
import pytest

from neuroarm.recording import provenance
from neuroarm.recording.records import DamagedRecord
from neuroarm.recording.verify import (
    AGREE,
    BEYOND,
    DIFFER,
    NOT_COMPARABLE,
    SAME,
    Verdict,
    append_verification,
    compare,
    same_setting,
    sample,
    stored_setting,
)

ROOT = Path(__file__).resolve().parents[2]
# one short record per machine setting it was made on (runs/verify*/: verify, the first,
# on x86-64-v4; verify_x86-64-v3): the test reruns the one made on this machine's setting
RECORDS = sorted(run for folder in (ROOT / "runs").glob("verify*") for run in folder.iterdir())
RECORD = RECORDS[0]
VERIFY = ROOT / "analysis" / "verify.py"
VERIFY_SAMPLE = ROOT / "analysis" / "verify_sample.py"


def _tasks(test_steps, test_reached):
    n = len(test_steps)
    return pd.DataFrame({"phase": ["test"] * n, "task": range(n), "cycle": [-1] * n,
                         "target": [i % 3 for i in range(n)], "target_xyz": [[0.0, 0.0, 0.5]] * n,
                         "steps": test_steps, "reached": test_reached, "diverged": [False] * n,
                         "final_error": [0.01] * n, "wall_s": [0.0] * n})  # fmt: skip


def _record(path: Path, tasks: pd.DataFrame) -> Path:
    path.mkdir(parents=True)
    tasks.to_parquet(path / "tasks.parquet", index=False)
    return path


@pytest.fixture
def machine_check(tmp_path):
    path = tmp_path / "machine_check.csv"
    # sd 8 steps and 0.5 points: tolerances 24 steps and 1.5 points
    path.write_text("outcome,sd\ntest_mean,8.0\ntest_reach,0.5\n")
    return path


def test_the_same_tasks_under_the_same_setting(tmp_path, machine_check):
    tasks = _tasks([500] * 200, [True] * 200)
    a, b = _record(tmp_path / "a", tasks), _record(tmp_path / "b", tasks.copy())
    assert compare(a, b, [], machine_check).verdict == SAME
    edited = tasks.copy()
    edited.loc[7, "steps"] = 501
    c = _record(tmp_path / "c", edited)
    got = compare(a, c, [], machine_check)
    assert got.verdict == DIFFER and "steps: 1 tasks differ, the first task 7" in got.detail


@pytest.mark.parametrize(
    ("rerun_steps", "reached", "verdict"),
    [
        (524.0, 200, AGREE),  # 24 steps apart: at the tolerance
        (524.5, 200, BEYOND),  # just past it
        (500.0, 197, AGREE),  # 1.5 points fewer reached: at the tolerance
        (500.0, 196, BEYOND),  # 2.0 points
    ],
)
def test_the_tolerance_at_its_edges(tmp_path, machine_check, rerun_steps, reached, verdict):
    record = _record(tmp_path / "a", _tasks([500.0] * 200, [True] * 200))
    rerun = _record(
        tmp_path / "b", _tasks([rerun_steps] * 200, [True] * reached + [False] * (200 - reached))
    )
    assert compare(record, rerun, ["machine cpu X"], machine_check).verdict == verdict


def test_a_short_record_elsewhere_is_not_comparable(tmp_path, machine_check):
    tasks = _tasks([500] * 199, [True] * 199)
    a, b = _record(tmp_path / "a", tasks), _record(tmp_path / "b", tasks)
    assert compare(a, b, ["numpy 1 -> 2"], machine_check).verdict == NOT_COMPARABLE


def test_the_setting_compares_versions_and_machine_but_not_neuroarms_version():
    now = {"versions": {"numpy": "2", "neuroarm": "0.2"},
           "machine": {"cpu": "A", "isa_level": "x86-64-v4", "numpy_simd": ["AVX2"]}}  # fmt: skip
    stored = {"versions": {"numpy": "2", "neuroarm": "0.1"}, "machine": dict(now["machine"])}
    assert same_setting(stored, now) == []
    stored["machine"]["isa_level"] = "x86-64-v3"
    assert same_setting(stored, now) == ["machine isa_level x86-64-v3"]
    assert "machine cpu unknown" in same_setting({"versions": now["versions"]}, now)


def test_the_kernels_are_compared_where_the_record_names_them():
    """Amendment: a record naming its OpenBLAS kernels is exact only with a rerun on the
    same kernels; one made before they were recorded is compared as before."""
    machine = {"cpu": "A", "isa_level": "x86-64-v4", "numpy_simd": ["AVX2"]}
    now = {"versions": {}, "machine": {**machine, "blas_kernels": ["x.so: Haswell"]}}
    assert same_setting({"versions": {}, "machine": dict(machine)}, now) == []
    named = {"versions": {}, "machine": {**machine, "blas_kernels": ["x.so: SkylakeX"]}}
    assert same_setting(named, now) == ["machine blas_kernels ['x.so: SkylakeX']"]
    named["machine"]["blas_kernels"] = ["x.so: Haswell"]
    assert same_setting(named, now) == []


@pytest.mark.parametrize("metadata", ["[]", "{", '{"n_tasks": 8}', '{"status": "running"}'])
def test_a_damaged_or_unfinished_record_is_refused(tmp_path, metadata):
    record = tmp_path / "r"
    shutil.copytree(RECORD, record)
    (record / "metadata.json").write_text(metadata)
    with pytest.raises(DamagedRecord):
        stored_setting(record)
    done = subprocess.run([sys.executable, str(VERIFY), str(record)], capture_output=True,
                          text=True, check=False)  # fmt: skip
    assert done.returncode == 4 and done.stderr.count("\n") == 1, done.stderr


def _made_here() -> Path | None:
    """The committed short record made on this machine's setting (versions and machine)."""
    now = {"versions": provenance.package_versions(), "machine": provenance.machine()}
    for record in RECORDS:
        stored = json.loads((record / "metadata.json").read_text())
        if not same_setting(provenance.last_segment(stored), now):
            return record
    return None


def test_the_committed_short_record_reruns_exactly(tmp_path):
    record = _made_here()
    if record is None:
        pytest.skip("exact equality is promised on a record's setting only, and no record "
                    f"of {[r.name for r in RECORDS]} was made on this one")  # fmt: skip
    done = subprocess.run(
        [sys.executable, str(VERIFY), str(record), "--scratch", str(tmp_path)],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert done.returncode == 0 and f"{record}: {SAME}" in done.stdout, done.stdout + done.stderr
    # the same record edited by hand is refused
    edited = tmp_path / "edited" / record.name  # a record's folder is its run name
    shutil.copytree(record, edited)
    tasks = pd.read_parquet(edited / "tasks.parquet")
    tasks.loc[3, "final_error"] += 1e-12
    tasks.to_parquet(edited / "tasks.parquet", index=False)
    done = subprocess.run(
        [sys.executable, str(VERIFY), str(edited), "--scratch", str(tmp_path / "again")],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert done.returncode == 1 and DIFFER in done.stdout, done.stdout + done.stderr


def test_each_verdict_is_logged_with_the_machine_and_code_that_reran_it(tmp_path):
    rerun = tmp_path / "scratch" / "fig2" / "run"
    rerun.mkdir(parents=True)
    machine = {"cpu": "AMD EPYC", "isa_level": "x86-64-v4", "blas_kernels": ["a: Haswell"]}
    segment = {"git_commit": "0123456789abcdef", "git_dirty": False, "machine": machine}
    (rerun / "metadata.json").write_text(json.dumps({"status": "complete", "segments": [segment]}))
    log = tmp_path / "verifications.csv"
    record = tmp_path / "runs" / "fig2" / "run"
    append_verification(log, record, rerun, Verdict(SAME, "every column"))
    append_verification(log, record, rerun, Verdict(DIFFER, "steps"))
    rows = pd.read_csv(log)
    assert list(rows.record) == ["fig2/run", "fig2/run"]
    assert list(rows.verdict) == [SAME, DIFFER]
    assert rows.iloc[0][["cpu", "isa_level", "blas_kernels", "rerun_commit"]].tolist() == [
        "AMD EPYC", "x86-64-v4", "a: Haswell", "0123456789ab",
    ]  # fmt: skip


def _meta(path: Path, **fields) -> None:
    path.mkdir(parents=True)
    (path / "metadata.json").write_text(json.dumps(fields))


def test_the_sample_is_each_experiments_smallest_made_record(tmp_path):
    """By hand: in fig2 the 300-step record, not the smaller reused or running ones; in
    fig3 the first by name of two 500-step records; an experiment of only a diverged
    record is left out."""
    _meta(tmp_path / "fig2" / "a", status="complete", total_steps=900)
    _meta(tmp_path / "fig2" / "b", status="complete", total_steps=300)
    _meta(tmp_path / "fig2" / "c", status="complete", total_steps=100, reused_from="fig2/b")
    _meta(tmp_path / "fig2" / "d", status="running", total_steps=50)
    _meta(tmp_path / "fig3" / "y", status="complete", total_steps=500)
    _meta(tmp_path / "fig3" / "x", status="complete", total_steps=500)
    _meta(tmp_path / "fig5" / "z", status="diverged", total_steps=10)
    (tmp_path / "fig5" / "no_metadata").mkdir()
    assert sample(tmp_path) == [tmp_path / "fig2" / "b", tmp_path / "fig3" / "x"]
    (tmp_path / "fig3" / "x" / "metadata.json").write_text("{torn")
    with pytest.raises(DamagedRecord, match=r"fig3/x: its metadata\.json cannot be read"):
        sample(tmp_path)


def test_the_samples_status_is_its_worst_processs():
    spec = importlib.util.spec_from_file_location("verify_sample", VERIFY_SAMPLE)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    status = module.overall_status
    assert status(Counter({0: 5})) == 0
    assert status(Counter({0: 4, 7: 1})) == 7
    assert status(Counter({0: 3, 7: 1, 2: 1})) == 2  # a crash outranks not comparable
    assert status(Counter({2: 1, 1: 1})) == 1
    assert status(Counter({1: 1, 4: 1})) == 4
    assert status(Counter({0: 1, 7: 0})) == 0


def test_a_rerun_config_fills_the_keys_added_since_the_record(tmp_path):
    """A committed record made before checkpoint.allow_code_change existed (the verify
    sample's controllers record) reruns with that key at today's default; a key the
    record holds keeps its value, and its outcome keys are untouched."""
    from omegaconf import OmegaConf

    from neuroarm.recording.verify import rerun_config

    made = (
        ROOT / "runs" / "controllers" / "jaco2_extra_gravity_paper_integral_ki20.0_t3_s2_77b3ae6f"
    )
    stored = OmegaConf.load(made / "config.yaml")
    assert "allow_code_change" not in stored.checkpoint
    stored.checkpoint.every_tasks = 7
    record = tmp_path / "controllers" / made.name
    record.mkdir(parents=True)
    OmegaConf.save(stored, record / "config.yaml")
    cfg = rerun_config(record, tmp_path / "scratch")
    assert cfg.checkpoint.allow_code_change is False
    assert cfg.checkpoint.every_tasks == 7
    assert cfg.results_root == str(tmp_path / "scratch") and cfg.record.plots is False
    for key, value in OmegaConf.to_container(stored.adaptation).items():
        assert OmegaConf.to_container(cfg.adaptation)[key] == value, key


def test_the_sample_of_a_missing_folder_is_one_line_and_status_2(tmp_path):
    done = subprocess.run([sys.executable, str(VERIFY_SAMPLE), str(tmp_path / "nowhere")],
                          capture_output=True, text=True)  # fmt: skip
    assert done.returncode == 2
    assert (
        done.stderr
        == f"neuroarm: verify-sample: {tmp_path / 'nowhere'} is not a folder of records\n"
    )
