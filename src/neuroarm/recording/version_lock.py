"""The locked package versions (``requirements.lock``) against the installed ones.

The lock file at the checkout's top lists every package with the exact version the
committed records were made with (``make lock`` rewrites it; ``make setup`` installs
it). A run under other versions still runs; it says so in one line when it starts, and
each segment of its record names the lock file's digest and every difference
(:func:`lock_record`). Outside a checkout (an installed wheel) there is no lock file,
and the record says so.
"""

from __future__ import annotations

import hashlib
import re
from importlib import metadata as importlib_metadata
from pathlib import Path
from typing import Any

LOCK_FILE = Path(__file__).resolve().parents[3] / "requirements.lock"
_PIN = re.compile(r"^([A-Za-z0-9][A-Za-z0-9._-]*)==([^\s\\;]+)")


def _canonical(name: str) -> str:
    """A package name as PyPI compares them (PEP 503)."""
    return re.sub(r"[-_.]+", "-", name).lower()


def locked_versions(text: str) -> dict[str, str]:
    """name -> version of every ``name==version`` line of a lock file's ``text``."""
    pins = (_PIN.match(line) for line in text.splitlines())
    return {_canonical(m.group(1)): m.group(2) for m in pins if m}


def version_differences(locked: dict[str, str]) -> dict[str, dict[str, str]]:
    """name -> {locked, installed} for every locked package installed at another version
    (``installed`` is ``not installed`` when it is missing)."""
    found = {}
    for name, version in sorted(locked.items()):
        try:
            installed = importlib_metadata.version(name)
        except importlib_metadata.PackageNotFoundError:
            installed = "not installed"
        if installed != version:
            found[name] = {"locked": version, "installed": installed}
    return found


def lock_record(lock_file: Path = LOCK_FILE) -> dict[str, Any]:
    """What a segment records of the lock: the file's SHA-256 and the differences, or
    ``{"file": None}`` where there is no lock file."""
    if not lock_file.is_file():
        return {"file": None}
    data = lock_file.read_bytes()
    return {
        "file": lock_file.name,
        "sha256": hashlib.sha256(data).hexdigest(),
        "differs": version_differences(locked_versions(data.decode())),
    }


def lock_line(record: dict[str, Any]) -> str | None:
    """The one line a run logs at start when its versions are not the lock's, else None."""
    if record.get("file") is None:
        return "no requirements.lock beside this code: the versions are recorded, not checked"
    differs = record["differs"]
    if not differs:
        return None
    listed = ", ".join(f"{n} {v['installed']} (locked {v['locked']})" for n, v in differs.items())
    return f"installed versions differ from requirements.lock: {listed}; the run goes on"
