"""neuroarm: Supic & Stewart (ICONS 2022) reproduced, a Jaco2 in MuJoCo learning its load
online with a Nengo spiking adaptive controller."""

import os

# Offscreen rendering on machines without a display: EGL (set before mujoco loads).
if "MUJOCO_GL" not in os.environ and not os.environ.get("DISPLAY"):
    os.environ["MUJOCO_GL"] = "egl"

from neuroarm.config import digest as config_hash
from neuroarm.config import schema

# conf/config.yaml names run directories with ${config_hash:} and starts from the schemas
# of neuroarm.config.schema; composing needs both registered.
config_hash.register()
schema.register()

__version__ = "0.1.0"
