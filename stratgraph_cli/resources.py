"""Locating the data that ships with stratgraph: grammar, library, robots, scenes, experiments.

In an installed wheel these live in ``stratgraph_cli/_data/``; in a checkout (or an
editable install) they are the top-level folders ``grammar/``, ``library/``,
``robots/``, ``examples/scenes/`` and ``examples/experiments/``.
"""

from __future__ import annotations

from pathlib import Path

_PACKAGE_DIR = Path(__file__).resolve().parent
_DATA_DIR = _PACKAGE_DIR / "_data"
_CHECKOUT_DIR = _PACKAGE_DIR.parent

_CHECKOUT_LAYOUT = {
    "grammar": _CHECKOUT_DIR / "grammar",
    "library": _CHECKOUT_DIR / "library",
    "robots": _CHECKOUT_DIR / "robots",
    "scenes": _CHECKOUT_DIR / "examples" / "scenes",
    "experiments": _CHECKOUT_DIR / "examples" / "experiments",
}


def data_dir(name: str) -> Path:
    """Return the folder of shipped data ``name`` (grammar, library, robots, scenes)."""
    packaged = _DATA_DIR / name
    if packaged.is_dir():
        return packaged
    return _CHECKOUT_LAYOUT[name]


def grammar_path() -> Path:
    """Path of the strategy language grammar (``stratgraph.lark``)."""
    return data_dir("grammar") / "stratgraph.lark"


def objects_dir() -> Path:
    """Folder of the shipped knowledge-base objects (``library/objects``)."""
    return data_dir("library") / "objects"


def strategies_dir() -> Path:
    """Folder of the shipped strategy library (``library/strategies``)."""
    return data_dir("library") / "strategies"


def robots_dir() -> Path:
    """Folder of the shipped robot descriptions (``robots/<name>/robot.yaml``)."""
    return data_dir("robots")


def scenes_dir() -> Path:
    """Folder of the shipped example scenes (``examples/scenes``)."""
    return data_dir("scenes")


def experiments_dir() -> Path:
    """Folder of the shipped Table II experiments (``examples/experiments``)."""
    return data_dir("experiments")
