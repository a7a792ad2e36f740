"""benchmarks/figures_profile.py splits a study's profile into parts by the functions'
cumulative time: a profile of known calls gives each part its own time and no other's."""

import cProfile
import importlib.util
import json
import pstats
import time

from conftest import ROOT

from neuroarm.recording.records import read_metadata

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


def test_every_function_a_part_names_exists():
    """A part counts a function by its file and name; a moved or renamed one would count
    zero seconds without a word."""
    import matplotlib.figure
    import scipy.stats._resampling
    import statsmodels.base.model
    import statsmodels.regression.linear_model

    import neuroarm

    package = ROOT / "src"
    libraries = {
        "matplotlib/figure.py": matplotlib.figure,
        "scipy/stats/_resampling.py": scipy.stats._resampling,
        "statsmodels/base/model.py": statsmodels.base.model,
        "statsmodels/regression/linear_model.py": statsmodels.regression.linear_model,
    }
    assert neuroarm.__file__.startswith(str(package))
    for functions in figures_profile.PARTS.values():
        for suffix, name in functions:
            if suffix in libraries:
                module = libraries[suffix]
                found = any(name in vars(v) for v in vars(module).values() if isinstance(v, type))
                assert name in vars(module) or found, (suffix, name)
            else:
                files = [f for f in package.rglob("*.py") if f.as_posix().endswith("/" + suffix)]
                assert len(files) == 1, (suffix, files)
                assert f"\ndef {name}(" in files[0].read_text(), (suffix, name)
