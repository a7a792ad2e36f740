"""neuroarm: Supic & Stewart (ICONS 2022) reproduced, a Jaco2 in MuJoCo learning its load
online with a Nengo spiking adaptive controller.

Subpackages, in the order the data flows: ``plant`` (arm and load), ``control`` (the
OSC), ``adaptation`` (the spiking network), ``task`` (targets, schedule, closed loop),
``runs`` (a run from its config, on disk), ``config`` (schemas and rules), ``analysis``
(statistics, verdicts, reports), ``viz`` (figures and video).
"""

import os

# Offscreen rendering on machines without a display: EGL. MuJoCo reads this when it is
# first imported, so it has to be set here, before any subpackage imports mujoco.
if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
    os.environ["MUJOCO_GL"] = "egl"

__version__ = "0.1.0"
