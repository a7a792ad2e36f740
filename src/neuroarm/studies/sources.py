"""Where a study's outputs come from, written beside them, and whether they still are what
the study would write now, told without computing them again.

Each study's files come with ``<out_dir>/sources/<study>.json`` (:func:`manifest`):

- ``outputs``: each file it wrote (relative to ``out_dir``) -> digest of its bytes;
- ``records``: each run record it read -> the record files it read (``metadata.json``,
  ``config.yaml``, the task table) and one digest of them, and ``listings``: each folder of
  records it listed -> the number of records in it and a digest of their names
  (:mod:`neuroarm.recording.reads`);
- ``code``: each file its result can depend on -> digest: the ``neuroarm`` modules its
  writer imports, directly or through others (found in their source, not by running
  them), the other files of their packages (the rules, the published numbers), ``conf/``
  and the lock file ``requirements.lock``;
- ``settings``: a digest of the analysis settings it was written under (those that shape
  its files: :func:`neuroarm.studies.registry.settings_digest`).

A digest is the first 16 hex digits of the SHA-256. :func:`problems` compares all of it
with the files as they are now: a study is stale when a file it wrote was edited or
lost, a record it read changed or left, a folder it listed holds another set of records
(a new run), its code changed, or (when asked) it was written under other settings. A
file under ``out_dir`` that no study wrote is named too. Checking hashes the files and
never runs a study: seconds, not minutes.
"""

from __future__ import annotations

import ast
import hashlib
import json
from collections import defaultdict
from functools import cache
from pathlib import Path

from neuroarm.recording import reads
from neuroarm.recording.reads import ReadLog

SOURCES = "sources"  # <out_dir>/sources/<study>.json
PACKAGE = Path(__file__).resolve().parents[1]  # src/neuroarm
ROOT = PACKAGE.parents[1]
CODE = (".py", ".pyc")  # beside a module, every other file counts (rules, tables)
# every study's code includes these: the configs, the lock, the published numbers
SHARED_INPUTS = ("conf", "requirements.lock", "src/neuroarm/data")


def short_digest(content: bytes) -> str:
    return hashlib.sha256(content).hexdigest()[:16]


def sources_path(out_dir: Path, study: str) -> Path:
    return Path(out_dir) / SOURCES / f"{study}.json"


def manifest(
    study_module: str, out_dir: Path, written: list[Path], read: ReadLog, settings: str
) -> str:
    """The sources file's text for a study whose writer is in ``study_module``, which wrote
    ``written`` (paths under ``out_dir``) and read what ``read`` holds, under the analysis
    settings whose digest is ``settings``."""
    outputs = {p.relative_to(out_dir).as_posix(): short_digest(p.read_bytes()) for p in written}
    by_record: dict[str, list[str]] = defaultdict(list)
    for path, digest in sorted(read.files.items()):
        by_record[Path(path).parent.as_posix()].append(f"{Path(path).name}:{digest}")
    records = {run: _files_and_digest(parts) for run, parts in by_record.items()}
    listings = {folder: _listing(names) for folder, names in sorted(read.listings.items())}
    sources = {
        "outputs": dict(sorted(outputs.items())),
        "records": records,
        "listings": listings,
        "code": code_digests(study_module),
        "settings": settings,
    }
    return json.dumps(sources, indent=1, sort_keys=True) + "\n"


def _files_and_digest(parts: list[str]) -> str:
    """``name:sha256`` per file read of one record -> ``"a.json+b.yaml <digest>"``."""
    names = "+".join(part.split(":")[0] for part in parts)
    return f"{names} {short_digest('|'.join(parts).encode())}"


def _listing(names: list[str]) -> str:
    return f"{len(names)} {short_digest(chr(10).join(sorted(names)).encode())}"


def problems(
    out_dir: Path, study: str, study_module: str, settings: str | None = None
) -> list[str]:
    """Why the study's stored outputs may not be what it would write now (empty: they
    are); with ``settings`` (a settings digest), also when they were written under others."""
    path = sources_path(out_dir, study)
    if not path.is_file():
        return [f"{study}: no {path} (its files were written before sources were kept)"]
    try:
        sources = json.loads(path.read_text())
        outputs, records = sources["outputs"], sources["records"]
        listings, code = sources["listings"], sources["code"]
    except (ValueError, KeyError, TypeError):
        return [f"{study}: {path} cannot be read as a sources file"]
    found = []
    for name, digest in outputs.items():
        output = Path(out_dir) / name
        if not output.is_file():
            found.append(f"{study}: {output} is missing")
        elif short_digest(output.read_bytes()) != digest:
            found.append(f"{study}: {output} is not the file the study wrote")
    changed = [run for run, stored in records.items() if _record_now(run, stored) != stored]
    if changed:
        found.append(f"{study}: {_some(changed)} read by it changed or left")
    for folder, listing in listings.items():
        names = reads.listed(Path(folder))
        if _listing(names) != listing:
            new = [n for n in names if f"{folder}/{n}" not in records]
            said = f" (new: {_some(new)})" if new else ""
            found.append(
                f"{study}: {folder} holds {len(names)} records, not {listing.split()[0]}{said}"
            )
    now = code_digests(study_module)
    edited = sorted(name for name in now.keys() | code.keys() if now.get(name) != code.get(name))
    if edited:
        found.append(f"{study}: its code changed ({_some(edited)})")
    if settings is not None and sources.get("settings") != settings:
        found.append(f"{study}: written under other analysis settings than these")
    return found


def _record_now(run: str, stored: str) -> str | None:
    """The record ``run``'s entry as its files are now, for the files ``stored`` names
    (None where one is gone)."""
    parts = []
    for name in stored.split()[0].split("+"):
        digest = _digest_now(Path(run) / name)
        if digest is None:
            return None
        parts.append(f"{name}:{digest}")
    return _files_and_digest(parts)


def _digest_now(path: Path) -> str | None:
    """:func:`~neuroarm.recording.reads.digest_now`, or None where the file is gone."""
    try:
        return reads.digest_now(path)
    except OSError:
        return None


def _some(names: list[str], shown: int = 3) -> str:
    more = f" and {len(names) - shown} more" if len(names) > shown else ""
    return ", ".join(names[:shown]) + more


def claimed(out_dir: Path, study: str) -> set[str]:
    """The files (relative to ``out_dir``) the study's sources file says it wrote."""
    try:
        return set(json.loads(sources_path(out_dir, study).read_text())["outputs"])
    except (OSError, ValueError, KeyError, TypeError):
        return set()


def unclaimed(out_dir: Path, claimed: set[str]) -> list[str]:
    """The files under ``out_dir`` (outside ``sources/`` and staging) no study wrote."""
    out_dir = Path(out_dir)
    files = [p for p in out_dir.rglob("*") if p.is_file()]
    return sorted(
        f"{p} was written by no study"
        for p in files
        if not p.relative_to(out_dir).parts[0].startswith((SOURCES, "."))
        and p.relative_to(out_dir).as_posix() not in claimed
    )


def code_digests(module: str) -> dict[str, str]:
    """Each file the study in ``module`` can depend on (see the module docstring), relative
    to the repository -> its digest."""
    files = set()
    for source in imported_closure(module):
        files.add(source)
        files.update(p for p in source.parent.iterdir() if p.is_file() and p.suffix not in CODE)
    for shared in SHARED_INPUTS:
        path = ROOT / shared
        if path.is_file():
            files.add(path)
        elif path.is_dir():
            files.update(p for p in path.rglob("*") if p.is_file() and p.suffix != ".pyc")
    return {p.relative_to(ROOT).as_posix(): short_digest(p.read_bytes()) for p in sorted(files)}


def imported_closure(module: str) -> set[Path]:
    """The source files of ``module`` and of every ``neuroarm`` module it imports, directly
    or not, with their enclosing packages' ``__init__.py`` (below ``neuroarm`` itself),
    found by reading the sources: no module is imported."""
    seen: set[Path] = set()
    todo = [module]
    while todo:
        name = todo.pop()
        source = source_of(name)
        if source is None or source in seen:
            continue
        seen.add(source)
        parts = name.split(".")
        todo += [".".join(parts[:i]) for i in range(2, len(parts))]
        todo += _imports_of(source)
    return seen


def source_of(module: str) -> Path | None:
    """The file of the ``neuroarm`` module ``module`` (``neuroarm`` itself and a name that
    is no module: None)."""
    parts = module.split(".")
    if parts[0] != "neuroarm" or len(parts) < 2:
        return None
    path = PACKAGE.joinpath(*parts[1:])
    for candidate in (path.with_suffix(".py"), path / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _imports_of(source: Path) -> list[str]:
    """:func:`_imports` of a source file, parsed once per version of it in a process (the
    check reads each study's closure, and the studies share most of theirs)."""
    stat = source.stat()
    return list(_imports(str(source), stat.st_size, stat.st_mtime_ns))


@cache
def _imports(source: str, size: int, mtime_ns: int) -> tuple[str, ...]:
    """The neuroarm modules a module's source imports (``from a import b``: ``a`` and
    ``a.b``, which :func:`source_of` drops where ``b`` is no module)."""
    found = []
    for node in ast.walk(ast.parse(Path(source).read_text())):
        if isinstance(node, ast.Import):
            found += [a.name for a in node.names if a.name.startswith("neuroarm.")]
        elif isinstance(node, ast.ImportFrom) and node.level == 0:
            if (node.module or "").startswith("neuroarm."):
                found.append(node.module)
                found += [f"{node.module}.{a.name}" for a in node.names]
    return tuple(found)
