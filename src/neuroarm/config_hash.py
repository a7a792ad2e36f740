"""A short digest of a run's config, so that every distinct config gets its own run directory.

``run_name`` in ``conf/config.yaml`` ends in ``${config_hash:}``: the first 8 hex digits
of the SHA-256 of the resolved config without the keys that say where, whether and how visibly a run
is stored (``run_name``, ``results_root``, ``force``, ``hydra``, ``progress``,
``record``). Changing any setting
that changes the run, e.g. ``task.threshold=0.05``, therefore lands in a new directory
instead of colliding with the default run; the same config always maps to the same one.
"""

from __future__ import annotations

import hashlib
import json

from omegaconf import DictConfig, OmegaConf

NOT_HASHED = ("run_name", "results_root", "force", "hydra", "progress", "record")
RESOLVER = "config_hash"


def config_digest(root: DictConfig) -> str:
    """8 hex digits identifying the run-defining part of ``root``."""
    kept = [key for key in root if key not in NOT_HASHED]
    content = OmegaConf.to_container(OmegaConf.masked_copy(root, kept), resolve=True)
    text = json.dumps(content, sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:8]


def _resolve(*, _root_: DictConfig) -> str:
    return config_digest(_root_)


def register() -> None:
    """Make ``${config_hash:}`` available to OmegaConf (idempotent)."""
    if not OmegaConf.has_resolver(RESOLVER):
        OmegaConf.register_new_resolver(RESOLVER, _resolve, use_cache=False)
