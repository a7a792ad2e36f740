"""A build's all-or-nothing publication: the outputs are written into a staging folder
inside the output folder first; once all are written, a complete new copy of the output
folder is assembled beside it (its unchanged files hard-linked, the new ones moved in)
and exchanged with it in one atomic rename (Linux ``renameat2(RENAME_EXCHANGE)``), so a
reader, or a kill, sees the old folder or the new one, never a mix. Where the file
system cannot exchange, the files are moved into place one by one (each move atomic).
The leftovers of builds whose process died are removed on the next build."""

from __future__ import annotations

import contextlib
import ctypes
import errno
import logging
import os
import shutil
import tempfile
from collections.abc import Iterable
from pathlib import Path

STAGING = ".staging-"  # <out_dir>/.staging-<pid>-<random>/: a build's files before the move
ASSEMBLY = ".assembly-"  # <parent>/.assembly-<pid>-<random>/: the new folder, then the old
_AT_FDCWD, _RENAME_EXCHANGE = -100, 2
log = logging.getLogger(__name__)


def remove_dead_staging(out_dir: Path) -> None:
    """Remove the staging folders (in ``out_dir``) and assembly folders (beside it) of
    builds whose process is gone (killed mid-build); a live build's are left alone."""
    for prefix, where in ((STAGING, out_dir), (ASSEMBLY, out_dir.parent)):
        for folder in where.glob(f"{prefix}*"):
            pid = folder.name.removeprefix(prefix).split("-", 1)[0]
            if not pid.isdigit() or not _alive(int(pid)):
                shutil.rmtree(folder, ignore_errors=True)


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    except PermissionError:  # another user's live process
        return True
    return True


def exchange(a: Path, b: Path) -> None:
    """Swap the paths ``a`` and ``b`` (both exist) in one atomic rename; raises OSError
    (``EINVAL``, ``ENOSYS``) where the file system or kernel cannot."""
    libc = ctypes.CDLL(None, use_errno=True)
    if not hasattr(libc, "renameat2"):
        raise OSError(errno.ENOSYS, "renameat2 is not available")
    done = libc.renameat2(_AT_FDCWD, os.fsencode(a), _AT_FDCWD, os.fsencode(b), _RENAME_EXCHANGE)
    if done != 0:
        code = ctypes.get_errno()
        raise OSError(code, os.strerror(code))


def _assemble(out_dir: Path, staging: Path, staged: list[Path], retired: set[Path]) -> Path:
    """A new folder beside ``out_dir``: its files (not its staging folders, nor the
    ``retired`` ones) hard-linked, then the staged files moved over them."""
    new = Path(tempfile.mkdtemp(prefix=f"{ASSEMBLY}{os.getpid()}-", dir=out_dir.parent))
    new.chmod(out_dir.stat().st_mode & 0o7777)  # mkdtemp's 0700 would become out_dir's
    for path in out_dir.rglob("*"):
        relative = path.relative_to(out_dir)
        if relative.parts[0].startswith(STAGING) or not path.is_file() or path in retired:
            continue
        (new / relative).parent.mkdir(parents=True, exist_ok=True)
        os.link(path, new / relative)
    for path in staged:
        target = new / path.relative_to(staging)
        target.parent.mkdir(parents=True, exist_ok=True)
        path.replace(target)
    return new


def publish(
    out_dir: Path, staging: Path, staged: list[Path], retired: Iterable[Path] = ()
) -> list[Path]:
    """Put the ``staged`` files (under ``staging``, inside ``out_dir``) into ``out_dir`` at
    their relative paths, and take the ``retired`` files (in ``out_dir``: a rebuilt
    study's outputs it no longer writes) out, all at once; return the staged files' final
    paths."""
    final = [out_dir / path.relative_to(staging) for path in staged]
    retired = {Path(path) for path in retired} - set(final)
    try:
        new = _assemble(out_dir, staging, staged, retired)
    except OSError as error:  # no hard links here: one move per file
        log.warning(
            "cannot assemble the new outputs beside %s (%s): moving each file", out_dir, error
        )
        return _move_each(staged, final, retired)
    try:
        exchange(new, out_dir)
    except OSError as error:
        log.warning("cannot exchange %s in one rename (%s): moving each file", out_dir, error)
        moved = [new / target.relative_to(out_dir) for target in final]
        return _move_each(moved, final, retired)
    finally:
        with contextlib.suppress(OSError):
            shutil.rmtree(new)  # after the exchange: the old folder
    return final


def _move_each(staged: list[Path], final: list[Path], retired: set[Path]) -> list[Path]:
    moved = [_move(path, target) for path, target in zip(staged, final, strict=True)]
    for path in retired:
        path.unlink(missing_ok=True)
    return moved


def _move(staged: Path, target: Path) -> Path:
    target.parent.mkdir(parents=True, exist_ok=True)
    return staged.replace(target)
