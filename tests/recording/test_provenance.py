"""A record names the code of every task: commit, dirty tree, source digest, versions per
segment; a resume under other code or versions is refused before anything is built."""

import shutil
import subprocess
from pathlib import Path

import pytest
from test_resume import crashed_run, same_tasks

from neuroarm.recording import provenance
from neuroarm.recording.provenance import CodeChanged, code_identity
from neuroarm.recording.records import load_tasks, read_metadata
from neuroarm.recording.runner import run

PACKAGE = Path(provenance.__file__).resolve().parents[1]


def git(repo: Path, *arguments: str) -> str:
    return subprocess.run(
        ["git", "-C", str(repo), *arguments], check=True, capture_output=True, text=True
    ).stdout.strip()


@pytest.fixture
def package_copy(tmp_path, monkeypatch) -> Path:
    """A committed copy of the package in its own git checkout, standing in for the code
    that runs (so a test can edit and commit it)."""
    repo = tmp_path / "checkout"
    shutil.copytree(PACKAGE, repo / "neuroarm", ignore=shutil.ignore_patterns("__pycache__"))
    git(repo.parent, "init", "-q", str(repo))
    git(repo, "-c", "user.email=t@t", "-c", "user.name=t", "add", "-A")
    git(repo, "-c", "user.email=t@t", "-c", "user.name=t", "commit", "-q", "-m", "first")
    monkeypatch.setattr(provenance, "PACKAGE_DIR", repo / "neuroarm")
    return repo / "neuroarm"


def edit(package: Path) -> None:
    """The change the issue made: the extra-gravity torque times 1.5 (never imported here:
    only the copy's bytes change)."""
    loads = package / "plant" / "loads.py"
    loads.write_text(loads.read_text() + "\n# extra gravity x 1.5\n")


def commit(package: Path) -> None:
    repo = package.parent
    git(repo, "-c", "user.email=t@t", "-c", "user.name=t", "commit", "-q", "-am", "edit")


def test_the_identity_names_commit_dirty_flag_and_digest(package_copy):
    first = code_identity(package_copy)
    assert first["git_commit"] == git(package_copy.parent, "rev-parse", "HEAD")
    assert first["git_dirty"] is False
    edit(package_copy)
    dirty = code_identity(package_copy)
    assert dirty["git_dirty"] is True and dirty["git_commit"] == first["git_commit"]
    assert dirty["source_digest"] != first["source_digest"]
    commit(package_copy)
    committed = code_identity(package_copy)
    assert committed["git_dirty"] is False and committed["git_commit"] != first["git_commit"]
    assert committed["source_digest"] == dirty["source_digest"], "same bytes, same digest"


def test_a_new_untracked_file_makes_the_tree_dirty(package_copy):
    (package_copy / "extra.py").write_text("X = 1\n")
    identity = code_identity(package_copy)
    assert identity["git_dirty"] is True


def test_outside_a_checkout_the_digest_still_names_the_code(tmp_path):
    copy = tmp_path / "neuroarm"
    shutil.copytree(PACKAGE, copy, ignore=shutil.ignore_patterns("__pycache__"))
    identity = code_identity(copy)
    assert identity["git_commit"] is None and identity["git_dirty"] is None
    assert identity["source_digest"] == code_identity(PACKAGE)["source_digest"]


def test_a_fresh_run_records_one_segment_of_this_code(tiny_config, package_copy):
    run_dir = run(tiny_config("record.plots=false"))
    meta = read_metadata(run_dir)
    [segment] = meta["segments"]
    assert segment["first_task"] == 0
    assert segment["git_commit"] == git(package_copy.parent, "rev-parse", "HEAD")
    assert segment["git_dirty"] is False
    assert segment["versions"]["nengo"] and segment["versions"]["numba"]
    assert meta["git_commit"] == segment["git_commit"]
    assert meta["source_digest"] == segment["source_digest"]
    # the machine: the CPU's model as /proc/cpuinfo names it, and only the SIMD
    # families that change numpy's last bits (not SSE or MMX, which every x86-64 has)
    cpu = next(
        (line.partition(":")[2].strip() for line in open("/proc/cpuinfo") if "model name" in line),
        None,
    )
    if cpu is not None:
        assert segment["machine"]["cpu"] == cpu
    assert all(isinstance(name, str) for name in segment["machine"]["numpy_simd"])
    assert not any(name.startswith(("SSE", "MMX")) for name in segment["machine"]["numpy_simd"])


@pytest.mark.parametrize("change", [commit, None], ids=["committed", "dirty"])
def test_a_resume_under_changed_code_is_refused_naming_both(
    tiny_config, tmp_path, monkeypatch, package_copy, change
):
    cfg, run_dir = crashed_run(tiny_config, tmp_path / "r", monkeypatch)
    before = read_metadata(run_dir)
    edit(package_copy)
    if change is not None:
        change(package_copy)
    now = code_identity()
    with pytest.raises(CodeChanged) as refused:
        run(cfg)
    line = str(refused.value)
    assert "\n" not in line
    assert before["source_digest"][:12] in line and now["source_digest"][:12] in line
    assert ("dirty" in line) == (change is None)
    assert "checkpoint.allow_code_change=true" in line and "checkpoint.resume=false" in line
    assert read_metadata(run_dir) == before, "a refused resume writes nothing"


def test_a_resume_under_other_package_versions_is_refused(tiny_config, tmp_path, monkeypatch):
    cfg, _ = crashed_run(tiny_config, tmp_path / "r", monkeypatch)
    versions = provenance.package_versions()
    monkeypatch.setattr(provenance, "package_versions", lambda: {**versions, "nengo": "9.9.9"})
    with pytest.raises(CodeChanged, match=r"nengo 4\.\S+ -> 9\.9\.9"):
        run(cfg)


def test_allowing_the_change_records_both_segments(
    tiny_config, tmp_path, monkeypatch, package_copy
):
    reference = load_tasks(
        run(tiny_config("checkpoint.every_tasks=10", f"results_root={tmp_path / 'a'}"))
    )
    cfg, run_dir = crashed_run(tiny_config, tmp_path / "b", monkeypatch)
    first = read_metadata(run_dir)["segments"]
    edit(package_copy)
    commit(package_copy)
    cfg.checkpoint.allow_code_change = True
    same_tasks(load_tasks(run(cfg)), reference)  # the edit was a comment: same numbers
    meta = read_metadata(run_dir)
    assert [s["first_task"] for s in meta["segments"]] == [0, 3]
    assert meta["segments"][0] == first[0], "the first segment's code is kept"
    assert meta["segments"][1]["git_commit"] != meta["segments"][0]["git_commit"]
    assert meta["segments"][1]["source_digest"] != meta["segments"][0]["source_digest"]
    assert meta["git_commit"] == first[0]["git_commit"], "the top level names the start"


def test_a_resume_under_the_same_code_goes_on_without_a_word(tiny_config, tmp_path, monkeypatch):
    cfg, run_dir = crashed_run(tiny_config, tmp_path, monkeypatch)
    run(cfg)
    segments = read_metadata(run_dir)["segments"]
    assert [s["first_task"] for s in segments] == [0, 3]
    assert segments[0]["source_digest"] == segments[1]["source_digest"]


def test_resume_false_starts_over_under_changed_code(
    tiny_config, tmp_path, monkeypatch, package_copy
):
    cfg, run_dir = crashed_run(tiny_config, tmp_path, monkeypatch)
    edit(package_copy)
    cfg.checkpoint.resume = False
    run(cfg)
    [segment] = read_metadata(run_dir)["segments"]
    assert segment["git_dirty"] is True
