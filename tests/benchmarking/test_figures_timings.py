"""benchmarks/figures_timings.py counts the studies a make_figures process wrote from the
registry's log: one line per study written, none for a study left as it was."""

import importlib.util

from conftest import ROOT, analysis_settings

from neuroarm.studies.registry import build

spec = importlib.util.spec_from_file_location(
    "figures_timings", ROOT / "benchmarks" / "figures_timings.py"
)
figures_timings = importlib.util.module_from_spec(spec)
spec.loader.exec_module(figures_timings)


def test_the_studies_written_are_read_from_the_registrys_log(tmp_path, caplog):
    caplog.set_level("INFO")
    settings = analysis_settings(tmp_path / "runs", tmp_path / "out", outputs=["precision"])
    (tmp_path / "runs").mkdir()
    build(settings)
    assert figures_timings.WRITTEN.findall(caplog.text) == ["precision"]
    caplog.clear()
    build(settings)
    assert "precision: its files are what it would write now" in caplog.text
    assert figures_timings.WRITTEN.findall(caplog.text) == []
