"""Floating-point precision of the network: 64 bits (the default) or 32.

nengo has one switch for it, ``nengo.rc["precision"]["bits"]``, read whenever it makes
an array: the network's parameters (encoders, transforms) as they are set and the
simulator's signals as they are built. :func:`nengo_precision` sets it for the span of
building one network, so that nengo's reference simulator and the fused kernel (which
reads what nengo built) both work at the chosen precision, and restores it after.
"""

from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager

import nengo
import numpy as np

PRECISIONS = (64, 32)


@contextmanager
def nengo_precision(bits: int) -> Iterator[np.dtype]:
    """Build nengo objects at ``bits`` (64 or 32) inside; yields the float dtype."""
    if bits not in PRECISIONS:
        raise ValueError(f"precision: {bits} is not allowed: one of {PRECISIONS}")
    before = nengo.rc.get("precision", "bits")
    nengo.rc.set("precision", "bits", str(bits))
    try:
        yield nengo.rc.float_dtype
    finally:
        nengo.rc.set("precision", "bits", before)
