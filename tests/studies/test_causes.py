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
