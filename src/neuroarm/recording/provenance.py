"""Where a run's numbers came from: the code that computed them and the package versions.

A run's code is named by :func:`code_identity`:

- ``git_commit``: the commit of the checkout the ``neuroarm`` package lies in (None
  outside a git checkout, e.g. an installed wheel);
- ``git_dirty``: whether the package's files differ from that commit (an edit, a new
  file), as ``git status`` sees them; None outside a checkout;
- ``source_digest``: SHA-256 of the package's own files (every ``.py``, ``.xml``,
  ``.yaml`` and ``.md`` below ``src/neuroarm``, by relative path and content). It names
  the code exactly, committed or not, inside a checkout or not.

The config is not part of it: ``config.yaml`` records that, and a different config never
shares a run directory (:mod:`neuroarm.config.digest`).

A resumed run continues only under the same source digest and the same package versions
(:func:`differences`), so that every task of one record was made by one program; each
resume is recorded as a segment with its own identity (``metadata.json``'s ``segments``).

Each segment also names the machine (:func:`machine`): the CPU model and the SIMD
extensions numpy dispatches to. The same code and versions on another CPU can differ in
the last bit: numpy's ``exp`` has AVX512F and AVX2 kernels, and nengo computes the
neurons' gains with it (measured: 13 of 400 gains of the abr_control reference ensemble
off by 4.4e-15 relative on an AVX2 machine, ``tests/control/test_reference_abr_control.py``),
so a run repeated elsewhere may take other steps. It is recorded, not refused.
"""

from __future__ import annotations

import hashlib
import os
import platform
import subprocess
from collections.abc import Callable
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import Any

from neuroarm.blas import cpu_flags, kernels
from neuroarm.recording.version_lock import lock_record

TRACKED_PACKAGES = (
    "neuroarm",
    "nengo",
    "mujoco",
    "numpy",
    "scipy",
    "numba",
    "hydra-core",
    "omegaconf",
)
PACKAGE_DIR = Path(__file__).resolve().parents[1]  # src/neuroarm
SOURCE_SUFFIXES = (".py", ".xml", ".yaml", ".md")
CONF_DIR = "conf"  # the package data of the configs (src/neuroarm/conf links to conf/)


def package_versions() -> dict[str, str]:
    versions = {"python": platform.python_version()}
    for name in TRACKED_PACKAGES:
        try:
            versions[name] = importlib_metadata.version(name)
        except importlib_metadata.PackageNotFoundError:
            versions[name] = "not installed"
    return versions


# numpy's dispatch targets that change its results' last bits (x86 and ARM)
SIMD_FAMILIES = ("AVX", "FMA", "ASIMD", "NEON", "SVE")


def machine() -> dict[str, Any]:
    """The CPU model (``/proc/cpuinfo``, else ``platform.processor()``), the SIMD
    extensions this CPU offers numpy, by numpy's names (e.g. ``AVX2``, ``AVX512F``), and
    the kernels each loaded OpenBLAS chose (:func:`neuroarm.blas.kernels`)."""
    cpu = platform.processor() or platform.machine()
    try:
        with open("/proc/cpuinfo") as info:
            for line in info:
                if line.startswith("model name"):
                    cpu = line.partition(":")[2].strip()
                    break
    except OSError:
        pass
    try:
        from numpy._core._multiarray_umath import __cpu_features__ as features
    except ImportError:  # numpy < 2
        from numpy.core._multiarray_umath import __cpu_features__ as features
    simd = sorted(name for name, on in features.items() if on and name.startswith(SIMD_FAMILIES))
    return {"cpu": cpu, "isa_level": isa_level(cpu_flags()), "cores": os.cpu_count(),
            "numpy_simd": simd, "blas_kernels": kernels()}  # fmt: skip


# the x86-64 micro-architecture levels (the psABI's), each by the /proc/cpuinfo flags it
# adds to the one below
ISA_LEVELS = (
    ("x86-64-v2", {"cx16", "lahf_lm", "popcnt", "sse4_1", "sse4_2", "ssse3"}),
    ("x86-64-v3", {"avx", "avx2", "bmi1", "bmi2", "f16c", "fma", "abm", "movbe", "xsave"}),
    ("x86-64-v4", {"avx512f", "avx512bw", "avx512cd", "avx512dq", "avx512vl"}),
)


def isa_level(flags: set[str] | None) -> str:
    """The highest x86-64 level whose flags (and every lower level's) ``flags`` hold:
    ``x86-64`` (the baseline) up to ``x86-64-v4``; the machine's name elsewhere."""
    if flags is None or platform.machine() not in ("x86_64", "AMD64"):
        return platform.machine() or "unknown"
    level = "x86-64"
    for name, needed in ISA_LEVELS:
        if not needed <= flags:
            break
        level = name
    return level


def _git(path: Path, *arguments: str) -> str | None:
    """``git -C path arguments``'s output, or None where git or the checkout is missing."""
    try:
        result = subprocess.run(
            ["git", "-C", str(path), *arguments],
            capture_output=True,
            text=True,
            check=False,
            timeout=10,
        )
    except (OSError, subprocess.TimeoutExpired):
        return None
    return result.stdout if result.returncode == 0 else None


def git_commit(path: Path) -> str | None:
    """The commit of the checkout ``path`` lies in, if it is one."""
    out = _git(path, "rev-parse", "HEAD")
    return out.strip() or None if out is not None else None


def git_dirty(path: Path) -> bool | None:
    """Whether the files below ``path`` differ from the checkout's commit (None: no
    checkout). Untracked files count, ignored ones (``__pycache__``) do not."""
    out = _git(path, "status", "--porcelain", "--untracked-files=all", "--", ".")
    return None if out is None else bool(out.strip())


def source_digest(package_dir: Path) -> str:
    """SHA-256 over the package's source files: each relative path, then its bytes.

    ``conf/`` is left out, whether it is the checkout's link or a wheel's copy: a run's
    own config is in its record, and the digest names the code."""
    digest = hashlib.sha256()
    files = sorted(
        p
        for p in package_dir.rglob("*")
        if p.suffix in SOURCE_SUFFIXES
        and p.is_file()
        and "__pycache__" not in p.parts
        and p.relative_to(package_dir).parts[0] != CONF_DIR
    )
    for path in files:
        digest.update(path.relative_to(package_dir).as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()


def code_identity(package_dir: Path | None = None) -> dict[str, Any]:
    """The commit, dirty flag and source digest of the package at ``package_dir``
    (default: the code running now)."""
    package_dir = PACKAGE_DIR if package_dir is None else package_dir
    return {
        "git_commit": git_commit(package_dir),
        "git_dirty": git_dirty(package_dir),
        "source_digest": source_digest(package_dir),
    }


def segment(first_task: int, at: str) -> dict[str, Any]:
    """One segment of a run's record: from ``first_task`` on, made by this code."""
    return {
        "at": at,
        "first_task": first_task,
        **code_identity(),
        "versions": package_versions(),
        "lock": lock_record(),
        "machine": machine(),
    }


def _segment_machines(metadata: dict[str, Any], name: Callable[[dict[str, Any]], str]) -> list[str]:
    """``name`` of each segment's machine that names its CPU, each once, in order of first
    use; ``["not recorded"]`` for a record made before segments named the machine."""
    found = [s.get("machine", {}) for s in metadata.get("segments") or []]
    return list(dict.fromkeys(name(m) for m in found if m.get("cpu"))) or ["not recorded"]


def cpus_of(metadata: dict[str, Any]) -> list[str]:
    """The CPU models a stored record's segments ran on (:func:`_segment_machines`)."""
    return _segment_machines(metadata, lambda machine: machine["cpu"])


def machines_of(metadata: dict[str, Any]) -> list[str]:
    """The machines a stored record's segments ran on (:func:`_segment_machines`): the CPU
    model with its ISA level where the segment recorded one (``AMD EPYC (x86-64-v3)``),
    so that two kinds of CPU sold under one model name are told apart."""

    def name(machine: dict[str, Any]) -> str:
        isa = machine.get("isa_level")
        return f"{machine['cpu']} ({isa})" if isa else machine["cpu"]

    return _segment_machines(metadata, name)


def last_segment(metadata: dict[str, Any]) -> dict[str, Any]:
    """The code and versions that made the latest tasks of a stored record. A record
    written before segments were recorded names only its commit and versions."""
    segments = metadata.get("segments")
    if segments:
        return segments[-1]
    return {
        "git_commit": metadata.get("git_commit"),
        "git_dirty": None,
        "source_digest": None,
        "versions": metadata.get("versions"),
    }


def differences(stored: dict[str, Any], now: dict[str, Any]) -> list[str]:
    """What differs between a stored segment's code and versions and ``now``'s, one
    phrase each; empty when the same source and versions would continue the run."""
    found = []
    if stored.get("source_digest") != now["source_digest"]:
        found.append(f"source {_described(stored)} -> {_described(now)}")
    before, after = stored.get("versions") or {}, now["versions"]
    for name in sorted(set(before) | set(after)):
        if before.get(name) != after.get(name):
            found.append(f"{name} {before.get(name)} -> {after.get(name)}")
    return found


class CodeChanged(RuntimeError):
    """A run would resume under other code or package versions than its record's."""


def refuse_other_code(run_dir: Path, stored: dict[str, Any]) -> None:
    """Raise :class:`CodeChanged` (one line naming both) unless the code and versions
    running now are those of ``stored``, the record's last segment."""
    now = {**code_identity(), "versions": package_versions()}
    changed = differences(stored, now)
    if changed:
        raise CodeChanged(
            f"{run_dir} was computed up to its checkpoint by other code: {'; '.join(changed)}. "
            "Rerun with checkpoint.resume=false (or force=true) to start it over, or with "
            "checkpoint.allow_code_change=true to continue it with both recorded"
        )


def _described(code: dict[str, Any]) -> str:
    """``<digest> (commit <commit>[, dirty])``, shortened to 12 hex digits each."""
    dirty = ", dirty" if code.get("git_dirty") else ""
    return f"{_short(code.get('source_digest'))} (commit {_short(code.get('git_commit'))}{dirty})"


def _short(value: str | None) -> str:
    return "unknown" if value is None else value[:12]
