"""The names a researcher imports from ``neuroarm`` itself, and that importing it stays
light (the entry scripts load ``neuroarm.startup`` before anything heavy)."""

import os
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest

import neuroarm
from neuroarm.adaptation.network_params import PARAMS as NETWORK


@pytest.mark.parametrize("name", neuroarm.__all__)
def test_every_public_name_is_the_defining_modules_object(name):
    module = __import__(neuroarm._PUBLIC[name], fromlist=[name])
    assert getattr(neuroarm, name) is getattr(module, name)


def test_an_unknown_name_is_an_attribute_error():
    with pytest.raises(AttributeError, match="no attribute 'Nope'"):
        _ = neuroarm.Nope


def test_importing_neuroarm_loads_no_simulation_library():
    code = (
        "import sys, neuroarm, neuroarm.startup\n"
        "heavy = [m for m in ('mujoco', 'nengo', 'numba', 'hydra') if m in sys.modules]\n"
        "print(heavy)\n"
    )
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert done.stdout.strip() == "[]"


def test_the_objects_compose_a_closed_loop_from_the_top_level():
    from neuroarm import OSC, Arm, ClosedLoop, NoLoad

    arm = Arm.load("twolink")
    arm.reset()
    target = arm.ee_position + np.array([0.03, 0.0, 0.0])  # in the arm's x-z plane
    reach = ClosedLoop(arm, OSC(arm), NoLoad(), max_joint_speed=50.0).reach(target, 1000, 0.01)
    assert reach.reached


def test_an_installed_wheel_imports_the_objects_and_composes_the_default_config(tmp_path):
    """Built as pip builds it, unpacked outside the checkout and imported from there: the
    public names, the default config and a study's rule, whose ``conf/`` and rule files
    travel as package data."""
    checkout = Path(__file__).resolve().parents[1]
    source = tmp_path / "source"
    source.mkdir()
    for name in ("pyproject.toml", "README.md"):
        shutil.copy(checkout / name, source / name)
    ignore = shutil.ignore_patterns("__pycache__", "*.egg-info")
    shutil.copytree(checkout / "src", source / "src", symlinks=True, ignore=ignore)
    shutil.copytree(checkout / "conf", source / "conf")
    wheels = tmp_path / "wheels"
    built = subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--quiet", "--no-deps", "--no-build-isolation",
         "--no-index", "--wheel-dir", str(wheels), str(source)],
        capture_output=True, text=True,
    )  # fmt: skip
    assert built.returncode == 0, built.stderr  # the build backend is the lock's (dev set)
    (wheel,) = wheels.glob("neuroarm-*.whl")
    installed = tmp_path / "installed"
    zipfile.ZipFile(wheel).extractall(installed)
    code = (
        "import neuroarm\n"
        "from neuroarm import Arm, OSC, ClosedLoop, DynamicsAdaptation\n"
        "from neuroarm.config.compose import CONF, compose\n"
        "print(neuroarm.__file__)\n"
        "print(CONF)\n"
        "print(compose().n_neurons)\n"
        "from neuroarm.studies.common.rules import rule_text\n"
        "print(len(rule_text('readings', 'readings_holdout_rule.md')))\n"
    )
    away = tmp_path / "elsewhere"
    away.mkdir()
    env = {**os.environ, "PYTHONPATH": str(installed)}
    done = subprocess.run(
        [sys.executable, "-c", code], cwd=away, env=env, capture_output=True, text=True
    )
    assert done.returncode == 0, done.stderr
    package_file, conf, n_neurons, rule_length = done.stdout.split()
    assert Path(package_file).is_relative_to(installed)
    assert Path(conf).is_relative_to(installed) and (Path(conf) / "config.yaml").is_file()
    assert int(n_neurons) == NETWORK["n_neurons"].default  # its one declaration
    rule = checkout / "src" / "neuroarm" / "studies" / "readings" / "readings_holdout_rule.md"
    assert int(rule_length) == len(rule.read_text())
