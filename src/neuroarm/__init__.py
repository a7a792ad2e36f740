"""neuroarm: Supic & Stewart (ICONS 2022) reproduced, a Jaco2 in MuJoCo learning its load
online with a Nengo spiking adaptive controller."""

from neuroarm import config_hash

# conf/config.yaml names run directories with ${config_hash:}; compose needs it registered.
config_hash.register()

__version__ = "0.1.0"
