"""Sources files: what a study read and wrote, and the check that tells, without running
the study, whether its stored outputs are still what the records and code give."""

import hashlib
import json
import os
import shutil
from pathlib import Path

import pytest
from conftest import CONF_DIR, ROOT, analysis_settings
from hydra import compose, initialize_config_dir
from test_paper import normal_steps, write_run

from neuroarm.recording import reads
from neuroarm.recording.listing import record_dirs
from neuroarm.recording.record_configs import read_config
from neuroarm.recording.records import load_tasks, read_metadata
from neuroarm.studies import registry, sources
from neuroarm.studies.common.settings import AnalysisSettings
from neuroarm.studies.registry import build


@pytest.fixture
def fig4_root(tmp_path):
    """Two Fig 4 runs (4 and 5 targets)."""
    for n in (4, 5):
        write_run(tmp_path / "runs", "fig4_target_count", f"t{n}",
                  train=normal_steps(700, 60, 80, n), test=normal_steps(600, 60, 100, n),
                  n_targets=n, n_neurons=5000, learning_rate=5e-5, task_name="paper")  # fmt: skip
    return tmp_path / "runs"


def sha(path) -> str:
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_reads_inside_a_block_are_noted_with_the_files_own_digest(fig4_root):
    run = fig4_root / "fig4_target_count" / "t4"
    read_metadata(run)  # outside any block: noted nowhere
    with reads.logged() as outer:
        with reads.logged() as inner:
            read_config(run)
        load_tasks(run)
        record_dirs(fig4_root)
    assert inner.files == {str(run / "config.yaml"): sha(run / "config.yaml")}
    assert outer.files == {
        str(run / name): sha(run / name) for name in ("config.yaml", "tasks.parquet")
    }
    assert outer.listings == {
        str(fig4_root): ["fig4_target_count"],
        str(fig4_root / "fig4_target_count"): ["t4", "t5"],
    }
    assert not reads.noting()


def test_a_hidden_folder_is_never_listed(fig4_root):
    (fig4_root / "fig4_target_count" / ".t6.replacing").mkdir()
    with reads.logged() as log:
        found = record_dirs(fig4_root, "fig4_target_count")
    assert [p.name for p in found] == ["t4", "t5"]
    assert log.listings[str(fig4_root / "fig4_target_count")] == ["t4", "t5"]


def test_the_import_closure_is_read_from_the_sources():
    """reads imports no neuroarm module; records imports (by hand, from its source)
    adaptation.activity, recording.reads, recording.schema and recording.saturation."""
    package = ROOT / "src" / "neuroarm"
    assert sources.imported_closure("neuroarm.recording.reads") == {
        package / "recording" / "reads.py",
        package / "recording" / "__init__.py",
    }
    closure = sources.imported_closure("neuroarm.recording.records")
    for module in ("adaptation/activity.py", "recording/schema.py", "recording/saturation.py"):
        assert package / module in closure
    assert package / "__init__.py" not in closure  # the top package would pull in all


@pytest.fixture(scope="module")
def built_once(tmp_path_factory):
    """The paper's outputs built once from two Fig 4 runs, with paths relative to the
    folder holding both (as make figures runs from the repository)."""
    base = tmp_path_factory.mktemp("built")
    for n in (4, 5):
        write_run(base / "runs", "fig4_target_count", f"t{n}",
                  train=normal_steps(700, 60, 80, n), test=normal_steps(600, 60, 100, n),
                  n_targets=n, n_neurons=5000, learning_rate=5e-5, task_name="paper")  # fmt: skip
    here = os.getcwd()
    os.chdir(base)
    try:
        build(analysis_settings(Path("runs"), Path("figures"), outputs=["paper"], n_resamples=100))
    finally:
        os.chdir(here)
    return base


@pytest.fixture
def paper_build(built_once, tmp_path, monkeypatch):
    """A copy of :func:`built_once` to change, as the working directory: (runs, outputs)."""
    shutil.copytree(built_once, tmp_path / "copy")
    monkeypatch.chdir(tmp_path / "copy")
    return Path("runs"), Path("figures")


def paper_problems(out):
    return sources.problems(out, "paper", registry.STUDIES["paper"].__module__)


@pytest.mark.reports
def test_a_fresh_build_is_what_its_sources_say(paper_build):
    _, out = paper_build
    assert paper_problems(out) == []
    stored = json.loads(sources.sources_path(out, "paper").read_text())
    assert {"table1.csv", "comparison.md", "fig4_target_count.png"} <= set(stored["outputs"])
    assert stored["outputs"]["comparison.md"] == sha(out / "comparison.md")[:16]
    assert "runs/fig4_target_count/t4" in stored["records"]


@pytest.mark.reports
def test_a_new_record_in_a_listed_folder_makes_the_study_stale(paper_build):
    root, out = paper_build
    write_run(root, "fig4_target_count", "t6", train=[500.0] * 40, test=[400.0] * 40,
              n_targets=6, n_neurons=5000, learning_rate=5e-5)  # fmt: skip
    [line] = paper_problems(out)
    assert "holds 3 records, not 2" in line and "t6" in line


@pytest.mark.reports
def test_an_edited_record_or_output_makes_the_study_stale(paper_build):
    root, out = paper_build
    metadata = root / "fig4_target_count" / "t5" / "metadata.json"
    metadata.write_text(metadata.read_text().replace('"seed": 0', '"seed": 1'))
    (out / "comparison.md").write_text("edited by hand\n")
    found = paper_problems(out)
    assert any("t5 read by it changed or left" in line for line in found)
    assert any("comparison.md is not the file the study wrote" in line for line in found)


@pytest.mark.reports
def test_changed_code_makes_the_study_stale(paper_build):
    """The stored digest of one code file altered: as if that file changed since."""
    _, out = paper_build
    path = sources.sources_path(out, "paper")
    stored = json.loads(path.read_text())
    stored["code"]["src/neuroarm/studies/paper/table1.py"] = "0" * 16
    path.write_text(json.dumps(stored))
    assert paper_problems(out) == ["paper: its code changed (src/neuroarm/studies/paper/table1.py)"]


def test_no_sources_file_and_an_unclaimed_file_are_named(tmp_path):
    (tmp_path / "sources").mkdir()
    (tmp_path / "old.png").write_bytes(b"x")
    (tmp_path / "kept.csv").write_text("a\n")
    assert "no " in sources.problems(tmp_path, "learning", "neuroarm.studies.learning.report")[0]
    assert sources.unclaimed(tmp_path, {"kept.csv"}) == [
        f"{tmp_path / 'old.png'} was written by no study"
    ]


def test_the_committed_figures_are_what_the_committed_records_give(monkeypatch):
    """paper_figures/ against its sources files (paths from the repository, where make
    figures runs): no new or changed record, no changed code, no edited or stray file
    (make figures writes them anew)."""
    monkeypatch.chdir(ROOT)
    with initialize_config_dir(config_dir=str(CONF_DIR), version_base="1.3"):
        made_by = compose("analysis", ["results_root=runs"])  # as make figures composes it
    assert registry.stale(ROOT / "paper_figures", AnalysisSettings.from_config(made_by)) == []


# the settings paper_build's outputs were written under
BUILT = {"outputs": ["paper"], "n_resamples": 100}


def stamps(out: Path) -> dict[str, tuple[int, bytes]]:
    return {str(p): (p.stat().st_mtime_ns, p.read_bytes()) for p in out.rglob("*") if p.is_file()}


@pytest.mark.reports
def test_a_fresh_study_is_not_written_again(paper_build, caplog):
    root, out = paper_build
    before = stamps(out)
    caplog.set_level("INFO")
    assert build(analysis_settings(root, out, **BUILT)) == []
    assert stamps(out) == before, "not one file touched"
    assert "paper: its files are what it would write now" in caplog.text


@pytest.mark.reports
def test_a_new_record_has_its_study_written_again(paper_build):
    root, out = paper_build
    write_run(root, "fig4_target_count", "t6", train=[500.0] * 40, test=[400.0] * 40,
              n_targets=6, n_neurons=5000, learning_rate=5e-5)  # fmt: skip
    written = build(analysis_settings(root, out, **BUILT))
    assert out / "table1.csv" in written
    assert paper_problems(out) == []
    assert (
        "runs/fig4_target_count/t6"
        in json.loads(sources.sources_path(out, "paper").read_text())["records"]
    )


@pytest.mark.reports
@pytest.mark.parametrize(
    "changed", [{"n_resamples": 101}, {"seed": 1}, {"margin": 0.1}, {"root": Path("elsewhere")}]
)
def test_other_settings_make_the_study_stale(paper_build, changed):
    root, out = paper_build
    same = registry.settings_digest(analysis_settings(root, out, **BUILT))
    assert sources.problems(out, "paper", registry.STUDIES["paper"].__module__, same) == []
    given = {**BUILT, **changed}
    other = registry.settings_digest(analysis_settings(given.pop("root", root), out, **given))
    assert sources.problems(out, "paper", registry.STUDIES["paper"].__module__, other) == [
        "paper: written under other analysis settings than these"
    ]


@pytest.mark.parametrize("unshaping", [{"jobs": 2}, {"out": "x"}, {"only_stale": False},
                                       {"outputs": ["paper", "readings"]}])  # fmt: skip
def test_where_and_how_many_are_not_settings_of_the_files(tmp_path, unshaping):
    base = analysis_settings(tmp_path, tmp_path / "out", **BUILT)
    values = {**BUILT, **unshaping}
    given = analysis_settings(tmp_path, tmp_path / values.pop("out", "out"), **values)
    assert registry.settings_digest(given) == registry.settings_digest(base)


def test_every_study_is_written_when_asked(tmp_path):
    """A fresh study (the 32-against-64 comparison over no runs: the choice is the
    registry's, the same for every study) is left alone, and written with only_stale off."""
    (tmp_path / "runs").mkdir()
    fresh = {"outputs": ["precision"]}
    assert build(analysis_settings(tmp_path / "runs", tmp_path / "out", **fresh))
    assert build(analysis_settings(tmp_path / "runs", tmp_path / "out", **fresh)) == []
    again = build(analysis_settings(tmp_path / "runs", tmp_path / "out", only_stale=False, **fresh))
    assert tmp_path / "out" / "sources" / "precision.json" in again
