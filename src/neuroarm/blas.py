"""Which OpenBLAS kernels compute a run's linear algebra, pinned so that CPU kinds agree.

numpy and scipy each ship an OpenBLAS that picks its kernels for the CPU when it loads:
``SkylakeX`` on an AVX-512 machine, ``Haswell`` on an AVX2 one, ``Zen`` on some AMD
ones. The compiled OSC's inverse and products (``np.linalg.inv``, ``@``) call scipy's,
and two kernel sets sum in different orders, so the same run on two CPU kinds differs
in the last bit within its first few tasks, and the closed loop turns that into other step
counts. numba's target CPU and numpy's own SIMD dispatch change no bit of the default
run. ``benchmarks/cpu_equality.py`` measures both on one machine, by making it choose
each kind's code (``benchmarks/results/cpu_equality.md``).

:func:`pin` sets ``OPENBLAS_CORETYPE=Haswell`` before numpy is first imported, so that
every x86-64 CPU with AVX2 and FMA (the Haswell kernels' instructions) runs the same
kernels. It leaves the variable alone where it is set already (the user's choice
stands), where ``NEUROARM_BLAS_PIN=0`` (OpenBLAS's own choice), where numpy was
imported first (OpenBLAS has loaded: too late), and on CPUs without those instructions.
:func:`kernels` reads what each loaded OpenBLAS chose, which every record's ``machine``
keeps; :func:`use_kernels_of` sets a rerun to a record's kernels.

Nothing here imports numpy: ``neuroarm/__init__`` calls :func:`pin` first of all.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

from threadpoolctl import threadpool_info

VARIABLE = "OPENBLAS_CORETYPE"
PINNED = "Haswell"
OFF = "NEUROARM_BLAS_PIN"  # set to 0: leave OpenBLAS its own choice
REQUIRED_FLAGS = frozenset({"avx2", "fma"})  # /proc/cpuinfo's names


def cpu_flags() -> set[str] | None:
    """The CPU's feature flags from ``/proc/cpuinfo`` (None where it has none)."""
    try:
        with open("/proc/cpuinfo") as info:
            for line in info:
                if line.startswith("flags"):
                    return set(line.partition(":")[2].split())
    except OSError:
        pass
    return None


_THIS_CPU = frozenset({"read /proc/cpuinfo"})  # pin's default: this CPU's flags


def pin(
    environ: dict[str, str] | None = None,
    loaded: bool | None = None,
    flags: set[str] | frozenset[str] | None = _THIS_CPU,
) -> str | None:
    """Set :data:`VARIABLE` to :data:`PINNED` in ``environ`` (``os.environ``) unless it
    is set, :data:`OFF` is ``0``, numpy is ``loaded`` (``"numpy" in sys.modules``) or
    the CPU's ``flags`` (:func:`cpu_flags`) lack :data:`REQUIRED_FLAGS`. Returns the
    kernels OpenBLAS will be asked for, or None where it chooses them itself."""
    environ = os.environ if environ is None else environ
    if VARIABLE in environ:
        return environ[VARIABLE]
    if environ.get(OFF) == "0":
        return None
    loaded = "numpy" in sys.modules if loaded is None else loaded
    flags = cpu_flags() if flags is _THIS_CPU else flags
    if loaded or flags is None or not REQUIRED_FLAGS <= flags:
        return None
    environ[VARIABLE] = PINNED
    return PINNED


def recorded_kernels(run_dir: Path) -> list[str] | None:
    """The OpenBLAS kernels a record's last segment ran (``metadata.json``'s
    ``machine.blas_kernels``); None for a record made before they were recorded, or one
    whose metadata cannot be read (the caller's own checks say why)."""
    try:
        metadata = json.loads((run_dir / "metadata.json").read_text())
        return metadata["segments"][-1]["machine"]["blas_kernels"]
    except (OSError, ValueError, KeyError, IndexError, TypeError):
        return None


def use_kernels_of(run_dir: Path, environ: dict[str, str] | None = None) -> str | None:
    """Before numpy loads, set ``environ`` (``os.environ``) so that a rerun of the record
    in ``run_dir`` runs its kernels: the ones it names, or, for a record that names none
    (made before they were recorded, under the kernels OpenBLAS chose for its CPU),
    OpenBLAS's own choice, the variable unset. Returns the kernels asked for."""
    environ = os.environ if environ is None else environ
    named = {line.rpartition(": ")[2] for line in recorded_kernels(run_dir) or []}
    if len(named) == 1:
        environ[VARIABLE] = named.pop()
        return environ[VARIABLE]
    environ.pop(VARIABLE, None)
    return None


def kernels() -> list[str]:
    """Each OpenBLAS a run loads (numpy's and scipy's) and the kernels it chose, e.g.
    ``["libscipy_openblas64_.so: Haswell", ...]`` (file names shortened; threadpoolctl).
    scipy.linalg, whose OpenBLAS the compiled OSC calls, is loaded first, so the list is
    the same whatever the caller had imported."""
    import scipy.linalg  # noqa: F401  (loads scipy's OpenBLAS)

    return sorted(
        f"{Path(info['filepath']).name}: {info.get('architecture')}"
        for info in threadpool_info()
        if info.get("internal_api") == "openblas"
    )
