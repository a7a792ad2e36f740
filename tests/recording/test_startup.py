"""Ctrl-C once a run has begun (neuroarm.startup.interrupt_at_ctrl_c): it raises
KeyboardInterrupt, and the finalizers it leaves half-built stay quiet, deterministically
(the end-to-end Ctrl-C tests in test_runner.py depend on where the signal lands)."""

import subprocess
import sys

SCRIPT = """
import os, signal, sys, time
from neuroarm import startup

class HalfBuilt:  # as llvmlite's OutputString when __init__ is interrupted
    def __del__(self):
        raise AttributeError("'HalfBuilt' object has no attribute '_ptr'")

startup.interrupt_at_ctrl_c()
HalfBuilt()
sys.stderr.write("--- interrupt\\n")
sys.stderr.flush()
try:
    os.kill(os.getpid(), signal.SIGINT)
    time.sleep(5)
except KeyboardInterrupt:
    sys.stderr.write("KeyboardInterrupt\\n")
HalfBuilt()
"""


def test_a_finalizer_fails_aloud_before_ctrl_c_and_quietly_after():
    result = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True,
                            timeout=60)  # fmt: skip
    before, _, after = result.stderr.partition("--- interrupt\n")
    assert result.returncode == 0, result.stderr
    assert "Exception ignored" in before and "_ptr" in before, "Python's own hook before"
    assert after == "KeyboardInterrupt\n", "silent after the interrupt"


LEAVE = """
import atexit, logging, sys
from neuroarm import startup

atexit.register(lambda: sys.stderr.write("finalized\\n"))
logging.basicConfig(stream=sys.stderr, format="%(message)s")
logging.getLogger("run").warning("logged before leaving")
sys.stdout.write("written, not flushed")
startup.leave_now(130)
sys.stderr.write("after leave_now\\n")
"""


def test_leaving_after_an_interrupt_flushes_and_runs_no_finalizer():
    """What the process wrote reaches its streams; no atexit handler (the interpreter's
    finalization, where a half-built object can crash) runs; the status is the one given."""
    result = subprocess.run([sys.executable, "-c", LEAVE], capture_output=True, text=True,
                            timeout=60)  # fmt: skip
    assert result.returncode == 130
    assert result.stdout == "written, not flushed"
    assert result.stderr == "logged before leaving\n"
