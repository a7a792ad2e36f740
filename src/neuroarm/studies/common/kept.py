"""What a study computes from its inputs, computed once per content and kept across
processes.

A bootstrap of a thousand tasks, a permutation baseline of 200 random forests: the same
inputs give the same result, bit for bit (every draw is seeded), so a result is kept
under :data:`neuroarm.recording.parsed_cache.MEASURES` as a pickle named by the SHA-256 of its
inputs' content, the computing module's source and its libraries' versions. A changed
input, a changed module or another library version computes anew; nothing is ever
invalidated by hand, and an empty cache (a clean checkout) computes the same values.
"""

from __future__ import annotations

import hashlib
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import pandas as pd

from neuroarm.recording import parsed_cache

T = TypeVar("T")


def content_digest(*parts: Any) -> str:
    """The SHA-256 of ``parts``' content: an array by its dtype, shape and bytes, a
    DataFrame by its columns, dtypes, index and values (an object column by its values'
    text), anything else by its ``repr``."""
    digest = hashlib.sha256()
    for part in parts:
        if isinstance(part, np.ndarray):
            digest.update(f"array|{part.dtype.str}{part.shape}|".encode())
            digest.update(np.ascontiguousarray(part).tobytes())
        elif isinstance(part, pd.DataFrame):
            digest.update(f"frame|{list(part.columns)}|{list(map(str, part.dtypes))}|".encode())
            texts = {c: str for c in part.columns if part[c].dtype == object}  # paths, names
            hashed = pd.util.hash_pandas_object(part.astype(texts), index=True)
            digest.update(hashed.to_numpy().tobytes())
        else:
            digest.update(f"value|{part!r}|".encode())
    return digest.hexdigest()


def kept(
    kind: str,
    compute: Callable[[], T],
    parts: tuple[Any, ...],
    module: str,
    libraries: tuple[str, ...],
) -> T:
    """``compute()``'s value, kept by the content of ``parts``, the source of the module
    file ``module`` (pass ``__file__``) and ``libraries``' versions."""
    key = content_digest(kind, _code(module, libraries), *parts)
    return parsed_cache.kept(kind, key, compute, root=parsed_cache.MEASURES)


@cache
def _code(module: str, libraries: tuple[str, ...]) -> str:
    """The module's code key, once per process (its source does not change in a run)."""
    return parsed_cache.code_key(Path(module), libraries=libraries)
