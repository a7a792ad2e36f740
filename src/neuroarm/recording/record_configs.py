"""A record's ``config.yaml``, read: parsed once per content across processes
(:mod:`neuroarm.recording.parsed_cache`), one read-only object per content in a process, and
noted by :mod:`neuroarm.recording.reads` as read."""

from __future__ import annotations

import hashlib
import io
from pathlib import Path
from typing import Any

from omegaconf import DictConfig, OmegaConf

from neuroarm.recording import parsed_cache, reads
from neuroarm.recording.records import CONFIG_FILE

# what a kept parse also depends on: this reader and the libraries
_READER_KEY = parsed_cache.code_key(Path(__file__))
# the configs read_config gave in this process, by content; each one's id -> its digest
# (held for the process, so no id is reused by another object)
_CONFIGS: dict[str, DictConfig] = {}
_DIGESTS: dict[int, str] = {}


def read_config(run_dir: Path) -> DictConfig:
    """A record's ``config.yaml`` as OmegaConf loads it, parsed once per content
    (:mod:`neuroarm.recording.parsed_cache`) and noted by :mod:`neuroarm.recording.reads`. It is
    read-only: one object per content serves every reader in the process."""
    path = Path(run_dir) / CONFIG_FILE
    digest = reads.digest_now(path)
    if digest not in _CONFIGS:
        content = path.read_bytes()  # the bytes parsed are the bytes noted
        digest = hashlib.sha256(content).hexdigest()
    reads.note_file(path, digest=digest)
    if digest not in _CONFIGS:
        key = f"{digest[:32]}-{_READER_KEY}"
        cfg = parsed_cache.kept(
            "configs", key, lambda: OmegaConf.load(io.StringIO(content.decode()))
        )
        OmegaConf.set_readonly(cfg, True)  # shared by every reader in this process
        _CONFIGS[digest], _DIGESTS[id(cfg)] = cfg, digest
    return _CONFIGS[digest]


def record_config_digest(cfg: Any) -> str | None:
    """The SHA-256 of the ``config.yaml`` that :func:`read_config` gave ``cfg`` from (None
    for any other config), so that what is derived from a record's config can be kept
    by its content."""
    return _DIGESTS.get(id(cfg))
