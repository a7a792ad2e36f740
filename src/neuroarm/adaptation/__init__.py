"""The spiking adaptive network: nengo objects, and the simulators that step them."""

from neuroarm.adaptation.dynamics import BACKENDS, DynamicsAdaptation
from neuroarm.adaptation.network import InterceptTriangle

__all__ = ["BACKENDS", "DynamicsAdaptation", "InterceptTriangle"]
