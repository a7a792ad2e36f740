"""benchmarks/figures_profile.py splits a study's profile into parts by the functions'
cumulative time: a profile of known calls gives each part its own time and no other's."""

import cProfile
import importlib.util
import json
import pstats
import time

from conftest import ROOT

from neuroarm.runs.records import read_metadata

spec = importlib.util.spec_from_file_location(
    "figures_profile", ROOT / "benchmarks" / "figures_profile.py"
)
figures_profile = importlib.util.module_from_spec(spec)
spec.loader.exec_module(figures_profile)


def test_a_profile_is_split_into_its_parts(tmp_path):
    (tmp_path / "metadata.json").write_text(json.dumps({"status": "complete"}))

    def study():
        for _ in range(50):
            read_metadata(tmp_path)
        time.sleep(0.05)  # neither reading nor any other part

    profiler = cProfile.Profile()
    started = time.perf_counter()
    profiler.runcall(study)
    wall = time.perf_counter() - started
    parts = figures_profile.part_seconds(pstats.Stats(profiler))
    assert set(parts) == set(figures_profile.PARTS)
    assert 0 < parts["reading"] < wall - 0.05
    assert all(seconds == 0 for part, seconds in parts.items() if part != "reading")
