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
import pickle
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any, TypeVar

import numpy as np
import pandas as pd

from neuroarm.recording import parsed_cache
from neuroarm.recording.held_tables import stacked_cells

T = TypeVar("T")


def content_digest(*parts: Any) -> str:
    """The SHA-256 of ``parts``' content: an array by its dtype, shape and bytes; a
    DataFrame by its columns, dtypes, index and values (an object column by its values'
    pickle, so an array in a cell counts by its bytes); a Series as a one-column frame;
    a list, tuple, dict or set by its items; a scalar (text, a number, None) by its
    ``repr``. Anything else is refused (TypeError): an object that reads files or holds
    state would be digested by its name, not by what it gives."""
    digest = hashlib.sha256()
    for part in parts:
        _update(digest, part)
    return digest.hexdigest()


SCALARS = (str, bytes, int, float, bool, type(None), np.generic)


def _update(digest: Any, part: Any) -> None:
    if isinstance(part, np.ndarray):
        digest.update(f"array|{part.dtype.str}{part.shape}|".encode())
        digest.update(np.ascontiguousarray(part).tobytes())
    elif isinstance(part, pd.Series):
        digest.update(f"series|{part.name!r}|".encode())
        _update(digest, part.to_frame(name="values"))
    elif isinstance(part, pd.DataFrame):
        digest.update(f"frame|{list(part.columns)}|{list(map(str, part.dtypes))}|".encode())
        objects = [c for c in part.columns if part[c].dtype == object]  # paths, arrays
        plain = part.drop(columns=objects)
        digest.update(pd.util.hash_pandas_object(plain, index=True).to_numpy().tobytes())
        for column in objects:
            _object_column(digest, part[column].tolist())
    elif isinstance(part, list | tuple):
        digest.update(f"{type(part).__name__}|{len(part)}|".encode())
        for item in part:
            _update(digest, item)
    elif isinstance(part, dict):
        digest.update(f"dict|{len(part)}|".encode())
        for key in sorted(part, key=repr):
            _update(digest, key)
            _update(digest, part[key])
    elif isinstance(part, set | frozenset):
        _update(digest, ("set", sorted(part, key=repr)))
    elif isinstance(part, SCALARS):
        digest.update(f"value|{part!r}|".encode())
    else:
        raise TypeError(f"content_digest: a {type(part).__name__} has no content digest")


def _object_column(digest: Any, values: list[Any]) -> None:
    """An object column's values: arrays of one shape and dtype (``target_xyz``) as one
    stacked array, anything else by its pickle."""
    array = stacked_cells(values)
    if array is not None:
        _update(digest, ("arrays", array))
    else:
        digest.update(pickle.dumps(values, protocol=pickle.HIGHEST_PROTOCOL))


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
