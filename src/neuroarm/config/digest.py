"""A short digest of a run's config, so that every distinct config gets its own run directory.

``run_name`` in ``conf/config.yaml`` ends in ``${config_hash:}``: the first 8 hex digits
of the SHA-256 of the resolved config without the keys of :data:`NOT_HASHED`, which say
where, whether and how visibly a run is stored, or how it is computed without changing a
number of it (``adaptation.threads``: results do not depend on the thread count;
``checkpoint``: a resumed run equals an uninterrupted one; both are tested). Changing any
setting that changes the run, e.g. ``task.threshold=0.05``, therefore lands in a new
directory instead of colliding with the default run; the same config always maps to the
same one.

Keys added after run records were committed (:data:`ADDED_AT_DEFAULT`) are left out of
the digest while they hold the value every earlier run had, so a new key never moves
an existing record to a new directory; any other value is hashed as usual. So
``adaptation.input_map=tfww`` (the map every run before the key had) hashes as the
records made with it, and the default ``sct`` gets new digests. A key that changes
nothing for the adaptive term a run uses (:data:`NETWORK_ONLY`) is left out of it too,
and PD only or the integral term, which scale no input, hash the ``joint_range`` mode as
the ``calibrate`` their records were made with.

An arm model given as a path to an MJCF file (``arm.model=/path/arm.xml``) is hashed by
its content too (:func:`external_model_digest`: the model as MuJoCo compiles it, every
included file and mesh resolved), so an edited model, or an edited file it includes,
names a new run directory and never reuses or resumes the old record. The shipped models,
named by their names, are hashed by name alone, as every record of them was.
"""

from __future__ import annotations

import hashlib
import json
from functools import cache
from pathlib import Path
from typing import Any

import mujoco
import numpy as np
from omegaconf import DictConfig, OmegaConf

from neuroarm.config.validation import ConfigError
from neuroarm.plant.arm import is_shipped, model_path

NOT_HASHED = (
    "run_name",
    "results_root",
    "force",
    "reuse",
    "allow_huge",
    "hydra",
    "progress",
    "record",
    "checkpoint",
    "adaptation.threads",
)
# key added later -> the value every run before it had (left out of the digest at it)
ADDED_AT_DEFAULT = {
    "adaptation.name": "network",
    "adaptation.integral": None,
    "adaptation.precision": 64,
    "adaptation.input_map": "tfww",
    "task.target_seed": None,
    "task.train_order": "cyclic",
    "task.test_targets": None,
    "task.dwell_steps": 0,
    "arm.targets.box_half_width": None,
    "adaptation.pes_reference_neurons": None,
}
# keys that change nothing unless the network adds the integral branch: left out of the
# digest of the other adaptive terms (their records predate the keys)
NETWORK_ONLY = ("adaptation.input_map", "adaptation.pes_reference_neurons")
# keys read by one input-scaling mode only: that mode, and the value a record made before
# the key is rerun with (the records of calibrate and fixed predate joint_range's keys);
# left out of the digest of the other modes
SCALING_MODE_ONLY = {
    "arm.input_scaling.velocity_bounds": ("joint_range", None),
    "arm.input_scaling.range_margin": ("joint_range", 0.0),
}
RESOLVER = "config_hash"
LABEL_RESOLVER = "adapter_label"


def run_defining(root: DictConfig) -> dict[str, Any]:
    """The resolved config as plain containers, without the keys of NOT_HASHED."""
    kept = [key for key in root if key not in NOT_HASHED]
    content = OmegaConf.to_container(OmegaConf.masked_copy(root, kept), resolve=True)
    for dotted in NOT_HASHED:  # top-level keys are masked above; group.key ones here
        _drop(content, dotted)
    network = content.get("adaptation", {}).get("name", "network") == "network"
    for dotted, earlier in ADDED_AT_DEFAULT.items():
        _drop(content, dotted, only_if=earlier)
    scaling = content.get("arm", {}).get("input_scaling", {})
    if not network:
        for dotted in NETWORK_ONLY:
            _drop(content, dotted)
        if scaling.get("mode") == "joint_range":  # no input to scale: the same run as the
            scaling["mode"] = "calibrate"  # records made before the mode, which kept theirs
    mode = scaling.get("mode")
    for dotted, (only_mode, _) in SCALING_MODE_ONLY.items():
        if mode != only_mode:
            _drop(content, dotted)
    _drop(content, "task.target_seed", only_if=content.get("seed"))  # the same as null
    model = content.get("arm", {}).get("model")
    if isinstance(model, str) and not is_shipped(model):
        content["arm"]["model_content"] = external_model_digest(model)
    return content


def external_model_digest(model: str) -> str:
    """SHA-256 of an MJCF file as MuJoCo compiles it (MJB bytes: its includes, meshes and
    defaults resolved), so a change to any file the model reads changes it. Computed
    once per version of the named file in a process (its path, size and modification
    time); a file it includes, edited while one process runs, is seen by the next."""
    path = Path(model_path(model)).resolve()
    stat = path.stat()
    try:
        return _compiled_digest(str(path), stat.st_size, stat.st_mtime_ns)
    except ValueError as error:  # MuJoCo's parse and compile errors
        why = " ".join(str(error).split())
        raise ConfigError(
            f"arm.model={model!r} is not allowed: MuJoCo cannot compile it ({why})"
        ) from None


@cache
def _compiled_digest(path: str, size: int, mtime_ns: int) -> str:
    compiled = mujoco.MjModel.from_xml_path(path)
    buffer = np.zeros(mujoco.mj_sizeModel(compiled), dtype=np.uint8)
    mujoco.mj_saveModel(compiled, None, buffer)
    return hashlib.sha256(buffer.tobytes()).hexdigest()


_ANY = object()


def _drop(content: dict[str, Any], dotted: str, only_if: Any = _ANY) -> None:
    """Remove ``group.key`` (or ``group.subgroup.key``) from ``content`` (if it holds
    ``only_if``, when given)."""
    *groups, key = dotted.split(".")
    node = content
    for group in groups:
        node = node.get(group) if isinstance(node, dict) else None
        if node is None:
            return
    if (
        groups
        and isinstance(node, dict)
        and key in node
        and (only_if is _ANY or node[key] == only_if)
    ):
        del node[key]


def config_digest(root: DictConfig) -> str:
    """8 hex digits identifying the run-defining part of ``root``."""
    text = json.dumps(run_defining(root), sort_keys=True, default=str)
    return hashlib.sha256(text.encode()).hexdigest()[:8]


def outcome_digest(root: DictConfig) -> str:
    """What decides a run's numbers (``run_defining`` without the experiment's name):
    equal for the same config run under two experiments (Fig 2's 5000 neurons, Fig 3's
    5e-5 and Fig 5 D are one config)."""
    kept = {k: v for k, v in run_defining(root).items() if k != "experiment_name"}
    return hashlib.sha256(json.dumps(kept, sort_keys=True, default=str).encode()).hexdigest()


def adapter_label(root: DictConfig) -> str:
    """The part of a run's name that says what adds the integral branch:
    ``n5000x5_lr5e-05`` (neurons x ensembles, learning rate; ``_f32`` appended at 32
    bits) for the network,
    ``integral_ki2.0`` for the classical integral term, ``pd_only`` for none."""
    adaptation = root.adaptation
    if adaptation.name == "integral":
        return f"integral_ki{adaptation.integral.ki}"
    if adaptation.name == "none":
        return "pd_only"
    bits = "_f32" if adaptation.get("precision", 64) == 32 else ""
    reference = adaptation.get("pes_reference_neurons")
    pes = "" if reference is None else f"_pes{reference}"
    return f"n{root.n_neurons}x{adaptation.n_ensembles}_lr{root.learning_rate}{bits}{pes}"


def _resolve(*, _root_: DictConfig) -> str:
    return config_digest(_root_)


def _label(*, _root_: DictConfig) -> str:
    return adapter_label(_root_)


def register() -> None:
    """Make ``${config_hash:}`` and ``${adapter_label:}`` available to OmegaConf
    (idempotent)."""
    if not OmegaConf.has_resolver(RESOLVER):
        OmegaConf.register_new_resolver(RESOLVER, _resolve, use_cache=False)
    if not OmegaConf.has_resolver(LABEL_RESOLVER):
        OmegaConf.register_new_resolver(LABEL_RESOLVER, _label, use_cache=False)


# conf/config.yaml's run_name uses both resolvers: importing this module registers them.
register()
