"""Command-line error reporting: a bad config is one line on stderr and exit status 2.

Hydra reports errors it finds while composing (a value of the wrong type, an unknown
key, a missing config file) over several lines of its own. :func:`run_app` asks Hydra to
re-raise them instead and prints each as one line that names the key, the value and what
is allowed. Any other exception keeps its full traceback: it is a bug, not bad input.
"""

from __future__ import annotations

import contextlib
import dataclasses
import errno
import os
import shutil
import sys
import tempfile
import time
from collections.abc import Callable, Iterator
from pathlib import Path
from typing import Any

from hydra.errors import HydraException, MissingConfigException
from hydra.experimental.callback import Callback
from omegaconf.errors import ConfigAttributeError, ConfigKeyError, OmegaConfBaseException

from neuroarm.config.schema import SCHEMAS
from neuroarm.config.validation import ConfigError
from neuroarm.recording.lock import NotWritable, RunInProgress
from neuroarm.recording.provenance import CodeChanged
from neuroarm.recording.records import DamagedRecord
from neuroarm.startup import interrupt_at_ctrl_c, interrupted_status, leave_now, was_interrupted

EXIT_INVALID_CONFIG = 2
EXIT_RUN_IN_PROGRESS = 3
EXIT_DAMAGED_RECORD = 4
EXIT_NOT_WRITABLE = 5
EXIT_CODE_CHANGED = 6
PREFIX = "neuroarm: invalid config: "
# what writing into a read-only, foreign or full place fails with (Hydra makes the run
# directory before a run starts)
# the structured schemas each group's files start from: not options a user can choose
SCHEMA_NAMES = frozenset(name for group, name in SCHEMAS if group is not None)
UNWRITABLE = (errno.EACCES, errno.EPERM, errno.EROFS, errno.ENOSPC, errno.ENOTDIR, errno.EEXIST)


def _one_line(text: str) -> str:
    return " ".join(text.split())


def _allowed_keys(error: OmegaConfBaseException) -> str:
    schema = getattr(error, "object_type", None)
    if schema is None or not dataclasses.is_dataclass(schema):
        return ""
    return "; allowed keys here: " + ", ".join(f.name for f in dataclasses.fields(schema))


def _config_error_within(error: BaseException) -> ConfigError | None:
    """The :class:`ConfigError` that ``error`` is, or that it was raised from."""
    seen: BaseException | None = error
    while seen is not None:
        if isinstance(seen, ConfigError):
            return seen
        seen = seen.__cause__ or seen.__context__
    return None


def describe(error: BaseException) -> str | None:
    """One line for a config error found while composing or validating, else None."""
    within = _config_error_within(error)  # e.g. raised resolving the run name's digest
    if within is not None:
        return str(within)
    cause = error.__cause__ if isinstance(error, HydraException) else error
    if isinstance(cause, OmegaConfBaseException) and getattr(cause, "full_key", None):
        key = cause.full_key
        if isinstance(cause, ConfigAttributeError | ConfigKeyError):
            return f"{key} is not a key of this config{_allowed_keys(cause)}"
        return f"{key}: {cause.msg.strip().splitlines()[0]}"
    if isinstance(error, HydraException | OmegaConfBaseException):
        text = str(error).split("Config search path")[0]
        if isinstance(error, MissingConfigException):  # a group's options, not its schema
            text = "\n".join(line for line in text.splitlines() if line.strip() not in SCHEMA_NAMES)
        return _one_line(text)
    return None


@contextlib.contextmanager
def exit_on_config_error() -> Iterator[None]:
    """Inside a Hydra job: a :class:`ConfigError` becomes one line and exit status 2; a
    run another process is running (:class:`RunInProgress`), one line and status 3; a
    damaged run record (:class:`DamagedRecord`), one line and status 4; a run directory
    that cannot be written (:class:`NotWritable`, or a disk that fills), one line and
    status 5; a resume under
    other code or package versions (:class:`CodeChanged`), one line and status 6."""
    try:
        yield
    except ConfigError as error:
        print(PREFIX + str(error), file=sys.stderr)
        sys.exit(EXIT_INVALID_CONFIG)
    except RunInProgress as error:
        print(f"neuroarm: {error}", file=sys.stderr)
        sys.exit(EXIT_RUN_IN_PROGRESS)
    except DamagedRecord as error:
        print(f"neuroarm: damaged run record: {error}", file=sys.stderr)
        sys.exit(EXIT_DAMAGED_RECORD)
    except NotWritable as error:
        print(f"neuroarm: {error}", file=sys.stderr)
        sys.exit(EXIT_NOT_WRITABLE)
    except CodeChanged as error:
        print(f"neuroarm: {error}", file=sys.stderr)
        sys.exit(EXIT_CODE_CHANGED)
    except OSError as error:  # a disk that fills mid-run: Hydra would add a line of its own
        if error.errno not in UNWRITABLE:
            raise
        print(f"neuroarm: {NotWritable.line(error)}", file=sys.stderr)
        sys.exit(EXIT_NOT_WRITABLE)


SKIPPED = "skipped"  # what a sweep's job returns for a point another process holds
# a folder where each skipped job of this sweep leaves a file, in whichever process (the
# basic launcher's jobs run in the main process, joblib's in workers that inherit it)
SKIPPED_DIR = "NEUROARM_SWEEP_SKIPPED"
_sweep_skipped: list[str] = []  # the points the last sweep of this process skipped
_sweep_planned: list[list[str]] = []  # every point of this process's sweep (CheckSweep)
_sweep_ended: set[frozenset[str]] = set()  # the points whose jobs have ended here


def plan_sweep(points: list[list[str]]) -> None:
    """Every point of the sweep about to launch, each its overrides: a sweep that stops
    names those that never finished (:func:`run_app`)."""
    _sweep_planned[:] = points
    _sweep_ended.clear()


def unfinished_points() -> list[str]:
    """The planned points of this process's sweep whose jobs have not ended here, each by
    the overrides that tell it from the others."""
    shared = set.intersection(*(set(p) for p in _sweep_planned)) if _sweep_planned else set()
    return [
        " ".join(o for o in point if o not in shared) or " ".join(point)
        for point in _sweep_planned
        if frozenset(point) not in _sweep_ended
    ]


def _say_unfinished() -> None:
    """After a stopped sweep's error line: one line naming the points that never finished
    (the failing one among them)."""
    unfinished = unfinished_points()
    if unfinished:
        _say_points(
            f"the sweep stopped with {len(unfinished)} of {len(_sweep_planned)} point(s) "
            "unfinished (the same command runs them)",
            unfinished,
        )


def _say_points(what: str, points: list[str]) -> None:
    """One stderr line: ``what``, then the sweep's ``points`` it names."""
    print(f"neuroarm: {what}: " + "; ".join(points), file=sys.stderr, flush=True)


def note_skipped(overrides: list[str]) -> None:
    """Leave a file naming a point this sweep skipped, for :class:`SweepSummary`."""
    where = os.environ.get(SKIPPED_DIR)
    if where and Path(where).is_dir():
        Path(where, f"{os.getpid()}-{time.monotonic_ns()}").write_text(" ".join(overrides))


class SweepSummary(Callback):
    """At a sweep's end, one line naming the points it skipped because another process
    held them (Hydra callback; each skipped job also prints its own line as it skips),
    and the sweep's exit status is then 3 (:func:`run_app`)."""

    def on_multirun_start(self, config: Any, **kwargs: Any) -> None:
        _sweep_skipped.clear()
        os.environ[SKIPPED_DIR] = tempfile.mkdtemp(prefix="neuroarm-skipped-")

    def on_job_end(self, config: Any, job_return: Any, **kwargs: Any) -> None:
        _sweep_ended.add(frozenset(job_return.overrides or ()))

    def on_multirun_end(self, config: Any, **kwargs: Any) -> None:
        _sweep_planned.clear()
        where = Path(os.environ.pop(SKIPPED_DIR, ""))
        if not where.name or not where.is_dir():
            return
        _sweep_skipped.extend(p.read_text() for p in sorted(where.iterdir()))
        shutil.rmtree(where, ignore_errors=True)
        if _sweep_skipped:
            _say_points(
                f"the sweep skipped {len(_sweep_skipped)} point(s) another process holds "
                "(rerun the same command once it is done)",
                _sweep_skipped,
            )


class CtrlCStopsRuns(Callback):
    """Once Hydra has composed the config, Ctrl-C raises ``KeyboardInterrupt`` again
    (Hydra callback; see :mod:`neuroarm.startup`): a run then stops between tasks and
    keeps the finished ones, and a sweep's launcher stops its jobs as it does by default.
    Listed after ``check_sweep``, whose composing of every point is still startup."""

    def on_run_start(self, config: Any, **kwargs: Any) -> None:
        interrupt_at_ctrl_c()

    def on_multirun_start(self, config: Any, **kwargs: Any) -> None:
        interrupt_at_ctrl_c()


def run_app(app: Callable[[], None], writes: str = "results_root") -> int:
    """Run a ``@hydra.main`` function; a config error becomes one line and status 2, a
    place that cannot be written one line and status 5 (naming ``writes``, the key that
    chooses it), an interrupt (Ctrl-C, or SIGTERM) one line and status 130 (143), left at
    once without the interpreter's finalizers (:func:`~neuroarm.startup.leave_now`), a
    sweep that skipped points another process held status 3 once its other points are
    done."""
    os.environ["HYDRA_FULL_ERROR"] = "1"  # Hydra re-raises; we print config errors ourselves
    try:
        app()
    except (KeyboardInterrupt, ImportError) as error:
        if not was_interrupted(error):  # a lazy import's ImportError may stand for Ctrl-C
            raise
        print(
            "neuroarm: interrupted; finished tasks are kept, the same command continues "
            "from the last checkpoint",
            file=sys.stderr,
        )
        leave_now(interrupted_status())  # no finalizers after an interrupt (startup.leave_now)
    except SystemExit as error:  # a job's one line (exit_on_config_error) is printed
        if error.code not in (0, None):
            _say_unfinished()
        raise
    except (ConfigError, HydraException, OmegaConfBaseException) as error:
        line = describe(error)
        if line is None:
            raise
        print(PREFIX + line, file=sys.stderr)
        _say_unfinished()
        return EXIT_INVALID_CONFIG
    except OSError as error:  # after: Hydra's MissingConfigException is an OSError
        if error.errno not in UNWRITABLE:
            raise
        print(f"neuroarm: {NotWritable.line(error, writes)}", file=sys.stderr)
        _say_unfinished()
        return EXIT_NOT_WRITABLE
    return EXIT_RUN_IN_PROGRESS if _sweep_skipped else 0
