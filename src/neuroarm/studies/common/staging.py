"""A build's all-or-nothing move: files are written into a staging folder inside the
output folder first, and moved into place (each move atomic) only once all are written;
staging folders of builds whose process died are removed on the next build."""

from __future__ import annotations

import os
import shutil
from pathlib import Path

STAGING = ".staging-"  # <out_dir>/.staging-<pid>-<random>/: a build's files before the move


def remove_dead_staging(out_dir: Path) -> None:
    """Remove the staging folders of builds whose process is gone (killed mid-build); a
    live build's folder is left alone."""
    for folder in out_dir.glob(f"{STAGING}*"):
        pid = folder.name.removeprefix(STAGING).split("-", 1)[0]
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


def move(staged: Path, target: Path) -> Path:
    target.parent.mkdir(parents=True, exist_ok=True)
    return staged.replace(target)
