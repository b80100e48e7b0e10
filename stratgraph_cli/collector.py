"""Pausing Python's cyclic garbage collector around work that allocates in bulk."""

from __future__ import annotations

import gc
from collections.abc import Iterator
from contextlib import contextmanager


@contextmanager
def collector_paused() -> Iterator[None]:
    """Pause Python's cyclic garbage collector: parsing, reading YAML and the temporal
    search allocate millions of small, acyclic objects (reference counting frees them),
    and the collector's passes over them cost more than the work itself on large inputs
    (a 10,000-arc chain: 3.8 s with, 1.5 s without; a scene of 10,000 obstacles: its
    YAML 2.9 s with, 1.2 s without)."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()
