"""make figures' publication: the output folder is exchanged whole, old or new, never a
mix (studies/common/staging.py)."""

import errno
import os

import pytest

from neuroarm.studies.common import staging
from neuroarm.studies.common.staging import ASSEMBLY, STAGING, publish, remove_dead_staging


def outputs(tmp_path):
    """An output folder with two stored files and a build's staging folder with a new
    version of one and a new file in a subfolder."""
    out = tmp_path / "paper_figures"
    (out / "reading_spec").mkdir(parents=True)
    (out / "a.md").write_text("old a")
    (out / "reading_spec" / "b.md").write_text("old b")
    stage = out / f"{STAGING}{os.getpid()}-x"
    (stage / "reading_spec").mkdir(parents=True)
    (stage / "a.md").write_text("new a")
    (stage / "reading_spec" / "c.md").write_text("new c")
    return out, stage, [stage / "a.md", stage / "reading_spec" / "c.md"]


def contents(out):
    return {str(p.relative_to(out)): p.read_text() for p in sorted(out.rglob("*.md"))
            if STAGING not in str(p)}  # fmt: skip


NEW = {"a.md": "new a", "reading_spec/b.md": "old b", "reading_spec/c.md": "new c"}


def test_the_folder_is_exchanged_whole(tmp_path):
    out, stage, staged = outputs(tmp_path)
    mode, before = out.stat().st_mode, out.stat().st_ino
    assert publish(out, stage, staged) == [out / "a.md", out / "reading_spec" / "c.md"]
    assert contents(out) == NEW
    assert out.stat().st_ino != before, "one rename put a new folder in place"
    assert out.stat().st_mode == mode
    assert sorted(p.name for p in tmp_path.iterdir()) == ["paper_figures"], "no leftovers"


def test_a_kill_before_the_exchange_leaves_the_old_outputs(tmp_path, monkeypatch):
    out, stage, staged = outputs(tmp_path)

    def killed(a, b):
        raise SystemExit("killed")

    monkeypatch.setattr(staging, "exchange", killed)
    with pytest.raises(SystemExit):
        publish(out, stage, staged)
    assert contents(out) == {"a.md": "old a", "reading_spec/b.md": "old b"}


def test_without_an_atomic_exchange_each_file_is_moved(tmp_path, monkeypatch):
    out, stage, staged = outputs(tmp_path)

    def unsupported(a, b):
        raise OSError(errno.EINVAL, "not on this file system")

    monkeypatch.setattr(staging, "exchange", unsupported)
    publish(out, stage, staged)
    assert contents(out) == NEW
    assert sorted(p.name for p in tmp_path.iterdir()) == ["paper_figures"]


def test_a_dead_builds_assembly_folder_is_removed_and_a_live_ones_kept(tmp_path):
    import subprocess
    import sys

    dead = subprocess.run([sys.executable, "-c", "import os; print(os.getpid())"],
                          capture_output=True, text=True, check=True)  # fmt: skip
    out = tmp_path / "paper_figures"
    out.mkdir()
    (tmp_path / f"{ASSEMBLY}{dead.stdout.strip()}-abc").mkdir()
    (tmp_path / f"{ASSEMBLY}{os.getpid()}-def").mkdir()
    remove_dead_staging(out)
    assert sorted(p.name for p in tmp_path.iterdir()) == [
        f"{ASSEMBLY}{os.getpid()}-def",
        "paper_figures",
    ]


@pytest.mark.parametrize("atomic", [True, False])
def test_a_retired_file_leaves_with_the_exchange_and_a_rewritten_one_stays(
    tmp_path, monkeypatch, atomic
):
    """b.md is retired (its study no longer writes it); a.md, retired too but written
    anew, stays; both with the atomic exchange and with the file-by-file fallback."""
    out, stage, staged = outputs(tmp_path)

    def unsupported(a, b):
        raise OSError(errno.EINVAL, "not on this file system")

    if not atomic:
        monkeypatch.setattr(staging, "exchange", unsupported)
    publish(out, stage, staged, retired=[out / "reading_spec" / "b.md", out / "a.md"])
    assert contents(out) == {"a.md": "new a", "reading_spec/c.md": "new c"}


def test_a_rebuilt_study_retires_only_its_own_old_files(tmp_path):
    """Build one study (the 32-against-64-bit comparison: the retiring is the registry's,
    the same for every study) over an output folder where it once wrote a file it no
    longer writes, beside another study's file: the first goes, the second stays."""
    import json

    from conftest import analysis_settings

    from neuroarm.studies.registry import build
    from neuroarm.studies.sources import sources_path

    out = tmp_path / "out"
    (tmp_path / "none").mkdir()
    settings = analysis_settings(tmp_path / "none", out, outputs=["precision"])
    build(settings)
    study = sources_path(out, "precision")
    claimed = json.loads(study.read_text())
    (out / "reading_x").mkdir()
    (out / "reading_x" / "old.png").write_text("a figure the study drew once")
    claimed["outputs"]["reading_x/old.png"] = "0" * 16
    study.write_text(json.dumps(claimed))
    (out / "sources" / "other.json").write_text(json.dumps({"outputs": {"other.md": "0"}}))
    (out / "other.md").write_text("another study's")
    build(settings)
    assert not (out / "reading_x" / "old.png").exists()
    assert (out / "other.md").read_text() == "another study's"


def test_the_longest_studies_start_first_and_every_chosen_one_starts_once():
    from neuroarm.studies.registry import LONGEST_COLD, STUDIES, started_first

    assert set(LONGEST_COLD) <= set(STUDIES)
    assert started_first(["paper", "readings", "target_sets", "causes"]) == [
        "target_sets", "paper", "readings", "causes"
    ]  # fmt: skip
    assert started_first(["readings", "causes"]) == ["readings", "causes"]
    assert sorted(started_first(list(STUDIES))) == sorted(STUDIES)
