"""The spiking adaptive network: nengo objects, and the simulators that step them."""

from neuroarm.adaptation.dynamics import DynamicsAdaptation
from neuroarm.adaptation.network import InterceptTriangle
from neuroarm.adaptation.network_params import BACKENDS

__all__ = ["BACKENDS", "DynamicsAdaptation", "InterceptTriangle"]
