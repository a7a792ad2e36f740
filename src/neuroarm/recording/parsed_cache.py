"""Record files parsed once, kept across processes by their content.

Reading a record is most of what a study does with it: OmegaConf parses a ``config.yaml``
in about 25 ms and a task table is read and checked against the schema in about 20 ms,
for each of some two thousand records, in every study that reads them. What a parse
gives is kept under :data:`CACHE` as a pickle named by the SHA-256 of the bytes parsed
and of the code and library versions that parse them (:func:`code_key`), so an edited
record, a changed reader or another pandas parses anew and nothing is ever invalidated
by hand. The studies keep what they compute from a record's values the same way, under
:data:`MEASURES`. A kept value is the one the parse gave (a pickle round trip keeps a DataFrame's
dtypes and an OmegaConf config's nodes), so a study reads the same values warm or cold
(tested). The folder can be deleted at any time; a read-only home parses every time.
"""

from __future__ import annotations

import hashlib
import os
import pickle
import tempfile
from collections.abc import Callable
from importlib.metadata import version
from pathlib import Path
from typing import TypeVar

ROOT = Path(os.environ.get("NEUROARM_CACHE", Path.home() / ".cache" / "neuroarm"))
CACHE = ROOT / "parsed"  # parsed record files
MEASURES = ROOT / "measures"  # what the studies compute from one record's values
LIBRARIES = ("omegaconf", "pandas", "pyarrow", "pandera", "numpy")
T = TypeVar("T")


def code_key(*sources: Path, libraries: tuple[str, ...] = LIBRARIES) -> str:
    """A digest of the reader's source files and of ``libraries``' versions."""
    digest = hashlib.sha256()
    for source in sources:
        digest.update(Path(source).read_bytes())
    for name in libraries:
        digest.update(f"{name}={version(name)};".encode())
    return digest.hexdigest()[:16]


def kept(kind: str, key: str, parse: Callable[[], T], root: Path | None = None) -> T:
    """``parse()``'s value, kept as ``root/kind/key.pkl`` (``root``: :data:`CACHE`
    unless given): read from there if it is there, else parsed and written (whole or not
    at all). ``parse`` raising leaves nothing kept, so a damaged record is refused every
    time it is read."""
    path = (CACHE if root is None else root) / kind / f"{key}.pkl"
    try:
        return pickle.loads(path.read_bytes())
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError):
        pass  # not kept yet, or kept by a pickle this Python cannot read
    value = parse()
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=path.parent, suffix=".tmp", delete=False) as f:
            f.write(pickle.dumps(value, protocol=pickle.HIGHEST_PROTOCOL))
        os.replace(f.name, path)
    except OSError:  # a read-only or full home: parse again next time
        pass
    return value
