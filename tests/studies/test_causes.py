"""The causes study's reference region: the solved half-width, and a current file."""

import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

from neuroarm.plant.arm import Arm
from neuroarm.studies.causes import reference_region as ref

ROOT = Path(__file__).resolve().parents[2]


def test_the_reference_reach_is_the_examples():
    assert ref.REACH_LENGTH == pytest.approx(np.sqrt(3 * 0.2**2))


def test_set_spacing_is_the_mean_over_distinct_pairs():
    # a right triangle 3-4-5: ordered pairs (3, 4, 5) twice each
    triangle = np.array([[0.0, 0.0, 0.0], [3.0, 0.0, 0.0], [0.0, 4.0, 0.0]])
    assert ref.set_spacing(triangle) == pytest.approx(4.0)


def test_the_configured_half_width_is_the_solved_one_and_spans_the_reach():
    arm = Arm.load("jaco2")
    configured = yaml.safe_load((ROOT / "conf/geometry/reference.yaml").read_text())
    half_width = ref.solve_half_width(arm)
    assert configured["box_half_width"] == pytest.approx(half_width)
    below = ref.mean_spacing(arm, ref.region_of(half_width - 0.01))
    above = ref.mean_spacing(arm, ref.region_of(half_width + 0.01))
    assert below < ref.REACH_LENGTH < above


def test_the_reference_region_file_is_current(tmp_path):
    out = tmp_path / "reference_region.md"
    subprocess.run(
        [sys.executable, "analysis/reference_region.py", "--out", str(out)], cwd=ROOT, check=True
    )
    committed = ROOT / "src/neuroarm/studies/causes/reference_region.md"
    assert out.read_text() == committed.read_text()


def test_the_studys_seeds_and_run_count_are_what_make_causes_runs(sweep_overrides):
    """``make causes`` (its seeds and its four sweeps per seed, expanded as Hydra's basic
    sweeper expands them over the causes experiment's own sweep) runs exactly the
    study's seeds and the number of runs it waits for before it judges."""
    import re

    from conftest import ROOT

    from neuroarm.studies.causes import measure

    makefile = (ROOT / "Makefile").read_text()
    seeds = tuple(int(s) for s in re.search(r"^CAUSES_SEEDS \?= (.+)$", makefile, re.M)[1].split())
    assert seeds == measure.SEEDS
    sweeps = re.findall(r"\$\(CAUSE_RUN\) seed=\$\$seed (.+?) \|\| exit 1", makefile)
    assert len(sweeps) == 4
    points = []
    for seed in seeds:
        for sweep in sweeps:
            points += sweep_overrides("+experiment=causes", f"seed={seed}", *sweep.split())
    assert len(points) == measure.EXPECTED_RUNS
