"""OpenBLAS's kernels are pinned before numpy loads, where they can be, and read back."""

import json
import os
import subprocess
import sys

import pytest

from neuroarm.blas import (
    OFF,
    PINNED,
    REQUIRED_FLAGS,
    VARIABLE,
    cpu_flags,
    pin,
    recorded_kernels,
    use_kernels_of,
)

AVX2_FMA = {"sse2", "avx", "avx2", "fma"}


def test_an_avx2_cpu_before_numpy_is_pinned():
    environ = {}
    assert pin(environ, loaded=False, flags=AVX2_FMA) == PINNED
    assert environ == {VARIABLE: "Haswell"}


def test_the_pin_can_be_turned_off():
    environ = {OFF: "0"}
    assert pin(environ, loaded=False, flags=AVX2_FMA) is None
    assert environ == {OFF: "0"}


def test_the_users_choice_stands():
    environ = {VARIABLE: "SkylakeX"}
    assert pin(environ, loaded=False, flags=AVX2_FMA) == "SkylakeX"
    assert environ == {VARIABLE: "SkylakeX"}


@pytest.mark.parametrize(
    ("loaded", "flags"),
    [
        (True, AVX2_FMA),  # numpy first: OpenBLAS has chosen already
        (False, {"sse2", "avx", "avx2"}),  # no FMA: the Haswell kernels would not run
        (False, {"sse2", "avx", "fma"}),  # no AVX2
        (False, None),  # no /proc/cpuinfo flags (not Linux x86)
    ],
)
def test_where_the_kernels_cannot_be_pinned_openblas_chooses(loaded, flags):
    environ = {}
    assert pin(environ, loaded=loaded, flags=flags) is None
    assert environ == {}


def fresh_process_kernels(first_import: str, env_extra: dict | None = None) -> list[str]:
    code = (
        f"import {first_import}\n"
        "import neuroarm, numpy, scipy.linalg\n"
        "from neuroarm.blas import kernels\n"
        "print('|'.join(kernels()))\n"
    )
    env = {k: v for k, v in os.environ.items() if k not in (VARIABLE, OFF)} | (env_extra or {})
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          env=env, check=True)  # fmt: skip
    return done.stdout.strip().split("|")


@pytest.mark.skipif(
    not REQUIRED_FLAGS <= (cpu_flags() or set()), reason="the pin needs AVX2 and FMA"
)
def test_importing_neuroarm_first_gives_every_openblas_the_pinned_kernels():
    found = fresh_process_kernels("neuroarm")
    assert len(found) == 2, "numpy's and scipy's OpenBLAS"
    assert all(line.endswith(f": {PINNED}") for line in found), found


def test_importing_numpy_first_leaves_its_openblas_to_choose():
    """numpy's OpenBLAS loads with numpy, before neuroarm can pin it; the record's
    machine then names the kernels it chose."""
    found = fresh_process_kernels("numpy")
    numpy_blas = [line for line in found if "openblas64_" in line]
    assert len(numpy_blas) == 1
    assert numpy_blas[0].partition(": ")[2] not in ("", "None")


def record_with(tmp_path, machine):
    (tmp_path / "metadata.json").write_text(json.dumps({"segments": [{"machine": machine}]}))
    return tmp_path


def test_a_rerun_runs_the_kernels_its_record_names(tmp_path):
    lines = ["libscipy_openblas-1.so: SkylakeX", "libscipy_openblas64_-2.so: SkylakeX"]
    environ = {VARIABLE: PINNED}
    assert use_kernels_of(record_with(tmp_path, {"blas_kernels": lines}), environ) == "SkylakeX"
    assert environ == {VARIABLE: "SkylakeX"}


@pytest.mark.parametrize(
    "machine",
    [
        {"cpu": "AMD EPYC"},  # made before the kernels were recorded
        {"blas_kernels": ["a.so: Haswell", "b.so: Zen"]},  # two kinds: no one to ask for
    ],
)
def test_a_record_naming_no_one_kernel_kind_is_rerun_under_openblass_own_choice(tmp_path, machine):
    environ = {VARIABLE: PINNED}
    assert use_kernels_of(record_with(tmp_path, machine), environ) is None
    assert environ == {}


def test_an_unreadable_record_names_no_kernels(tmp_path):
    (tmp_path / "metadata.json").write_text("{")
    assert recorded_kernels(tmp_path) is None
    assert recorded_kernels(tmp_path / "missing") is None
