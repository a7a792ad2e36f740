"""neuroarm: Supic & Stewart (ICONS 2022) reproduced, a Jaco2 in MuJoCo learning its load
online with a Nengo spiking adaptive controller.

Subpackages, in the order the data flows: ``plant`` (arm and load), ``control`` (the
OSC), ``adaptation`` (the spiking network), ``task`` (targets, schedule, closed loop),
``runs`` (a run from its config, on disk), ``config`` (schemas and rules), ``studies``
(statistics, verdicts, reports), ``viz`` (figures and video), ``benchmarking``.

The objects a researcher uses are importable from here (:data:`__all__`)::

    from neuroarm import Arm, OSC, ClosedLoop, DynamicsAdaptation, InputScaling

Each is imported when first asked for, so ``import neuroarm`` (and the entry scripts'
``neuroarm.startup``, which must load before anything heavy) stays light.
"""

import importlib
import os

from neuroarm.blas import pin

# The same OpenBLAS kernels on every x86-64 CPU with AVX2 (neuroarm.blas): OpenBLAS reads
# the variable when numpy first loads it, so it has to be set here, before any numpy.
pin()

# Offscreen rendering on machines without a display: EGL. MuJoCo reads this when it is
# first imported, so it has to be set here, before any subpackage imports mujoco.
if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
    os.environ["MUJOCO_GL"] = "egl"

__version__ = "0.1.0"

# public name -> the module that defines it
_PUBLIC = {
    "Arm": "neuroarm.plant.arm",
    "ExtraGravity": "neuroarm.plant.loads",
    "PointMass": "neuroarm.plant.loads",
    "NoLoad": "neuroarm.plant.loads",
    "OSC": "neuroarm.control.osc",
    "Controller": "neuroarm.control.controller",
    "DynamicsAdaptation": "neuroarm.adaptation.dynamics",
    "IntegralTerm": "neuroarm.adaptation.integral",
    "InputScaling": "neuroarm.adaptation.scaling",
    "joint_range_scaling": "neuroarm.adaptation.scaling",
    "Adapter": "neuroarm.adaptation.adapter",
    "ClosedLoop": "neuroarm.task.loop",
    "Reach": "neuroarm.task.loop",
    "compose": "neuroarm.api",
    "build": "neuroarm.api",
    "targets": "neuroarm.api",
    "schedule": "neuroarm.api",
    "tasks": "neuroarm.api",
    "run": "neuroarm.api",
    "load_tasks": "neuroarm.recording.records",
}
__all__ = sorted(_PUBLIC)


def __getattr__(name: str):
    if name not in _PUBLIC:
        raise AttributeError(f"module 'neuroarm' has no attribute {name!r}")
    return getattr(importlib.import_module(_PUBLIC[name]), name)


def __dir__() -> list[str]:
    return sorted([*globals(), *__all__])
