"""What a run needs to know about how Hydra launched it.

- :func:`multirun`: one of several runs of a sweep (``-m``)?
- :func:`parallel_jobs`: how many runs share this machine at once: ``n_jobs`` of the
  joblib launcher, else 1 (the basic launcher runs one after another; submitit gives
  each job its own CPUs, which ``os.sched_getaffinity`` already reports).
"""

from __future__ import annotations

import os

from hydra.core.hydra_config import HydraConfig
from hydra.types import RunMode


def multirun() -> bool:
    return HydraConfig.initialized() and HydraConfig.get().mode == RunMode.MULTIRUN


def parallel_jobs() -> int:
    if not HydraConfig.initialized():
        return 1
    launcher = HydraConfig.get().launcher
    if "Joblib" not in str(launcher.get("_target_", "")):
        return 1
    n_jobs = int(launcher.get("n_jobs", 1) or 1)
    return len(os.sched_getaffinity(0)) if n_jobs < 0 else n_jobs
