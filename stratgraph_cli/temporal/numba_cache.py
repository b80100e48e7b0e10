"""Where numba keeps the compiled search's machine code: the user's cache folder.

numba's default (``__pycache__`` beside the source) lands inside site-packages, which
is often read-only and is shared by every user. :func:`configure` points numba at
``$XDG_CACHE_HOME/stratgraph/numba`` (``~/.cache/stratgraph/numba`` by default) unless
``NUMBA_CACHE_DIR`` is already set; it must run before the ``@njit(cache=True)``
modules are imported (:mod:`~stratgraph_cli.temporal.dense_driver` does that). The
first process on a machine compiles (tens of seconds); every later one loads the code.
That first compilation leaves a marker (:func:`mark_warm`) keyed on the temporal
package's sources and the numba and Python versions, so a caller with a deadline can
tell a load (~1-2 s) from a compilation (:func:`is_warm`) before it starts either.
"""

from __future__ import annotations

import hashlib
import os
import sys
from importlib import metadata
from pathlib import Path


def cache_dir() -> Path:
    """The folder for stratgraph's numba cache."""
    base = os.environ.get("XDG_CACHE_HOME") or str(Path.home() / ".cache")
    return Path(base) / "stratgraph" / "numba"


def configure() -> str | None:
    """Set numba's cache folder (if the user did not); the folder in use, or None when
    numba's default stays (the user's folder cannot be created)."""
    chosen = os.environ.get("NUMBA_CACHE_DIR")
    if not chosen:
        folder = cache_dir()
        try:
            folder.mkdir(parents=True, exist_ok=True)
        except OSError:
            return None
        chosen = os.environ["NUMBA_CACHE_DIR"] = str(folder)
    numba = sys.modules.get("numba")
    if numba is not None:  # imported already: numba read the environment then
        numba.config.CACHE_DIR = chosen
    return chosen


def _marker() -> Path:
    """The file whose presence says the cache holds this code's machine code."""
    key = hashlib.sha1()
    try:
        key.update(metadata.version("numba").encode())
    except metadata.PackageNotFoundError:
        pass
    key.update(sys.version.encode())
    for source in sorted(Path(__file__).parent.glob("*.py")):
        stat = source.stat()
        key.update(f"{source.name}:{stat.st_mtime_ns}:{stat.st_size}".encode())
    folder = Path(os.environ.get("NUMBA_CACHE_DIR") or cache_dir())
    return folder / f"warm-{key.hexdigest()[:16]}"


def is_warm() -> bool:
    """Whether this code's compiled search was compiled into the cache before."""
    try:
        return _marker().is_file()
    except OSError:
        return False


def mark_warm() -> None:
    """Record that the compiled search ran from the cache folder (best effort)."""
    try:
        _marker().touch()
    except OSError:
        pass
